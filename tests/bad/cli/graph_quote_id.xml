<diagram name="graph_quote_id" t_end="1" output_step="0.1" solver="cvode-bdf" rtol="1e-6" atol="1e-8">
  <block id="a&quot;b\" type="Constant" value="1"/>
  <block id="g" type="Gain" k="2"/>
  <connect from="a&quot;b\.out" to="g.in"/>
</diagram>
