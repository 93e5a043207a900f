<diagram>
  <param name="x" value="1"/>
  <subsystem id="a" file="cycle_a.xml"/>
</diagram>
