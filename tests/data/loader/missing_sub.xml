<diagram>
  <block id="g" type="TestGain"/>
  <subsystem id="s" file="does_not_exist.xml"/>
</diagram>
