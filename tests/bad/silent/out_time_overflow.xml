<diagram name="out_time_overflow" t_end="1e10" output_step="1" solver="cvode-bdf" rtol="1e-6" atol="1e-8">
  <block id="c" type="Constant" value="1"/>
  <block id="a" type="UnitDelay" period="1/999999937"/>
  <connect from="c.out" to="a.in"/>
  <log signal="a.out" name="a"/>
</diagram>
