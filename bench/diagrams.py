#!/usr/bin/env python3
"""Writes the benchmark diagrams that bench/compare.sh and bench/devices.sh run with
`blocksim run FILE --out DIR --quiet` (the whole program: load, compile, run, CSV).

    python3 bench/diagrams.py DIR            writes every diagram below into DIR
    python3 bench/diagrams.py --list         prints their names, one a line

Load and compile (N = 1k, 10k, 100k blocks; rk4, step 0.01 s, t_end 1 s, one logged column):
  chain_N    Sine -> Gain -> ... -> Gain -> Integrator        (depth N, inherited shapes)
  wide_N     N/2 pairs Integrator <-> Gain, x' = -a x          (attributes over <param>s)
  subsys_N   the chain, its Gains 10 to an inline <subsystem>   (addresses over 2 levels)
The run (Fcn-heavy, N = 1k, 10k blocks; rk4, step 1 ms, t_end 10 s (1k) and 1 s (10k)):
  fcn_N      N/2 pairs Integrator <-> Fcn "-a*u + b*sin(w*t) - c*u^3"
The same diagrams as bench/bench_scaling generates in memory (chain, wide, subsys).
"""
import os
import sys

ROOT = '<diagram name="{name}" t_end="{t_end}" output_step="0.1" solver="rk4" step="{step}">\n'
SIZES = {"1k": 1000, "10k": 10000, "100k": 100000}


def chain(name, n):
    x = [ROOT.format(name=name, t_end=1, step=0.01)]
    x.append('  <block id="src" type="Sine" amplitude="1" frequency="1"/>\n')
    prev = "src.out"
    for i in range(1, n - 1):
        x.append(f'  <block id="g{i}" type="Gain" k="1.0001"/>\n')
        x.append(f'  <connect from="{prev}" to="g{i}.in"/>\n')
        prev = f"g{i}.out"
    x.append('  <block id="x" type="Integrator" x0="0"/>\n')
    x.append(f'  <connect from="{prev}" to="x.in"/>\n')
    x.append('  <log signal="x.out" name="x"/>\n</diagram>\n')
    return "".join(x)


def wide(name, n):
    x = [ROOT.format(name=name, t_end=1, step=0.01)]
    x.append('  <param name="a" value="0.5"/>\n  <param name="x_init" value="2*a"/>\n')
    for i in range(1, n // 2 + 1):
        x.append(f'  <block id="x{i}" type="Integrator" x0="x_init"/>\n')
        x.append(f'  <block id="k{i}" type="Gain" k="-a"/>\n')
        x.append(f'  <connect from="x{i}.out" to="k{i}.in"/>\n')
        x.append(f'  <connect from="k{i}.out" to="x{i}.in"/>\n')
    x.append('  <log signal="x1.out" name="x1"/>\n</diagram>\n')
    return "".join(x)


def subsys(name, n):
    x = [ROOT.format(name=name, t_end=1, step=0.01)]
    x.append('  <block id="src" type="Sine" amplitude="1" frequency="1"/>\n')
    prev = "src.out"
    gains = n - 2
    for s, first in enumerate(range(1, gains + 1, 10), start=1):
        x.append(f'  <subsystem id="s{s}">\n    <inport name="u"/>\n')
        inner = "u"
        for i in range(first, min(first + 10, gains + 1)):
            x.append(f'    <block id="g{i}" type="Gain" k="1.0001"/>\n')
            x.append(f'    <connect from="{inner}" to="g{i}.in"/>\n')
            inner = f"g{i}.out"
        x.append(f'    <outport name="y" from="{inner}"/>\n  </subsystem>\n')
        x.append(f'  <connect from="{prev}" to="s{s}.u"/>\n')
        prev = f"s{s}.y"
    x.append('  <block id="x" type="Integrator" x0="0"/>\n')
    x.append(f'  <connect from="{prev}" to="x.in"/>\n')
    x.append('  <log signal="x.out" name="x"/>\n</diagram>\n')
    return "".join(x)


def fcn(name, n):
    x = [ROOT.format(name=name, t_end=10 if n <= 1000 else 1, step=0.001)]
    x.append('  <param name="a" value="0.5"/>\n  <param name="b" value="0.1"/>\n'
             '  <param name="c" value="0.01"/>\n')
    for i in range(1, n // 2 + 1):
        x.append(f'  <block id="x{i}" type="Integrator" x0="{1 + (i % 7) * 0.1:.1f}"/>\n')
        x.append(f'  <block id="f{i}" type="Fcn" expr="-a*u + b*sin({1 + i % 5}*t) - c*u^3"/>\n')
        x.append(f'  <connect from="x{i}.out" to="f{i}.in"/>\n')
        x.append(f'  <connect from="f{i}.out" to="x{i}.in"/>\n')
    x.append('  <log signal="x1.out" name="x1"/>\n</diagram>\n')
    return "".join(x)


def diagrams():
    out = {}
    for kind in (chain, wide, subsys):
        for tag, n in SIZES.items():
            out[f"{kind.__name__}_{tag}"] = (kind, n)
    for tag in ("1k", "10k"):
        out[f"fcn_{tag}"] = (fcn, SIZES[tag])
    return out


def main(argv):
    if len(argv) == 2 and argv[1] == "--list":
        print("\n".join(diagrams()))
        return 0
    if len(argv) != 2 or argv[1].startswith("-"):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    os.makedirs(argv[1], exist_ok=True)
    for name, (kind, n) in diagrams().items():
        with open(os.path.join(argv[1], name + ".xml"), "w") as f:
            f.write(kind(name, n))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
