<?xml version="1.0"?>
<!-- tests/data/report/report_small.json: y = 3 c, c = 2 (the fact of doc/facts_t1.json). -->
<diagram name="exp_t_gain" t_end="0.1" solver="rk4" step="0.1" output_step="0.1">
  <block id="c" type="Constant" value="2"/>
  <block id="g" type="Gain" k="3"/>
  <connect from="c.out" to="g.in"/>
  <log signal="g.out" name="y"/>
</diagram>
