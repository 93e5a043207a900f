<diagram>
  <param name="outer" value="2"/>
  <subsystem id="s" file="uses_outer.xml"/>
</diagram>
