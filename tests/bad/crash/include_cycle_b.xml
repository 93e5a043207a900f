<diagram>
  <!-- includes the file that included it -->
  <subsystem id="a" file="include_cycle_a.xml"/>
</diagram>
