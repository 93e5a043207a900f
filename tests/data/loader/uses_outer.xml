<diagram>
  <!-- 'outer' is a parameter of the including file, invisible here -->
  <block id="g" type="TestGain" k="outer"/>
</diagram>
