<diagram>
  <param name="gain" value="2"/>
  <subsystem id="s" file="nested/level3.xml" kk="gain"/>
</diagram>
