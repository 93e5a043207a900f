<?xml version="1.0"?>
<!-- tests/data/report/report_small.json: an experiment of doc/ that no fact names (the report
     runs it too: every exp_*.xml of a document's folder). -->
<diagram name="exp_t_extra" t_end="0.1" solver="rk4" step="0.1" output_step="0.1">
  <block id="c" type="Constant" value="1"/>
  <log signal="c.out" name="c"/>
</diagram>
