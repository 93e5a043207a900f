<?xml version="1.0"?>
<!-- figure texts with `command`: gnuplot must show them, never run them -->
<diagram name="figure_backquote" t_end="1" solver="rk4" step="0.5" output_step="0.5">
  <block id="src" type="Constant" value="1"/>
  <log signal="src.out" name="y"/>
  <figure id="f" number="1" caption="caption `touch $BLOCKSIM_PWNED/pwned_caption`"
          note="note `touch $BLOCKSIM_PWNED/pwned_note`"
          xlabel="x `touch $BLOCKSIM_PWNED/pwned_xlabel`" ylabel="y `touch $BLOCKSIM_PWNED/pwned_ylabel`">
    <series x="t" y="y" title="series `touch $BLOCKSIM_PWNED/pwned_title`"/>
  </figure>
</diagram>
