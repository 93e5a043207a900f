<?xml version="1.0"?>
<!-- figure text that names the path the run used: ${path?VALUE=TEXT|...} -->
<diagram name="figure_text_choice" t_end="1" solver="rk4" step="0.5" output_step="0.5">
  <param name="path" type="string" value="line"/>
  <param name="c" value="1"/>
  <block id="src" type="Constant" value="1"/>
  <log signal="src.out" name="y"/>
  <figure id="f" number="1" caption="${path?line=Straight line|helix=Helix c = ${c}}: y"
          note="${path?line=on the line|*=on ${path} with c = ${cc}}">
    <series x="t" y="y" title="y"/>
  </figure>
</diagram>
