<diagram>
  <subsystem id="b" file="cycle_b.xml"/>
</diagram>
