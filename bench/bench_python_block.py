"""Benchmark of blocks written in Python (not a test): the cost of one Python block call, and a
3-state system as one Python block against the same system in built-in blocks.

    PYTHONPATH=build/python /usr/bin/python3 bench/bench_python_block.py [--repeat 5]
    PYTHONPATH=build/python /usr/bin/python3 bench/bench_python_block.py --case NAME

1. Per-call overhead: a 20 s rk4 run (step 1e-4, 200k steps) of Clock -> block -> Integrator,
   the block once a Python block whose outputs() returns {"y": u["u"][0]} (feedthrough), once
   a built-in Gain k = 1. The number of outputs() calls is counted in a separate run (a
   subclass that counts); per call = (CPU of the Python run - CPU of the built-in run) / calls.
2. The mass-spring-damper with a first-order actuator (3 states, one input, one output), as
   one Python block (outputs() and derivatives()) against a StateSpace block, under rk4
   (step 1e-4, 20 s) and cvode-bdf (rtol 1e-8, 2000 s): CPU of each and the ratio.
CPU is user + sys of this process (the run's thread included), the minimum over --repeat runs
after one warm-up run. --case NAME runs one case once (for a paired timer over processes):
trivial, gain, msd_python, msd_builtin, msd_python_bdf, msd_builtin_bdf.
"""
import argparse
import os
import sys
import time

import blocksim


class Pass(blocksim.PythonBlock):
    input_ports = {"u": 1}
    output_ports = {"y": 1}

    def outputs(self, t, x, u, p):
        return {"y": u["u"][0]}


CALLS = [0]


class CountingPass(Pass):
    def outputs(self, t, x, u, p):
        CALLS[0] += 1  # the benchmark's own counter: a real block keeps nothing
        return {"y": u["u"][0]}


class MassSpringActuator(blocksim.PythonBlock):
    input_ports = {"u": 1}
    output_ports = {"x": 1}
    parameters = {"m": 1.0, "k": 4.0, "c": 0.4, "tau": 0.25}
    continuous_states = 3
    feedthrough = []

    def outputs(self, t, x, u, p):
        return {"x": x[0]}

    def derivatives(self, t, x, u, p):
        pos, vel, force = x
        return [vel, (force - p["k"] * pos - p["c"] * vel) / p["m"], (u["u"][0] - force) / p["tau"]]


RK4 = dict(t_end=20, solver="rk4", step=1e-4, output_step=0.1)
BDF = dict(t_end=2000, solver="cvode-bdf", rtol=1e-8, atol=1e-10, output_step=0.1)


def passthrough(block):
    b = blocksim.Builder("pass", **RK4)
    b.add("clk", "Clock")
    if block is None:
        b.add("blk", "Gain", k=1)
        b.connect("clk.out", "blk.in")
        b.connect("blk.out", "x.in")
    else:
        b.add("blk", block)
        b.connect("clk.out", "blk.u")
        b.connect("blk.y", "x.in")
    b.add("x", "Integrator")
    b.log("x.out", "x")
    return b.load()


def msd(python, settings):
    b = blocksim.Builder("msd", **settings)
    b.add("u", "Step", time=0.5, after=2)
    if python:
        b.add("plant", MassSpringActuator)
        b.connect("u.out", "plant.u")
        b.log("plant.x", "x")
    else:
        b.add("plant", "StateSpace", A=[[0, 1, 0], [-4, -0.4, 1], [0, 0, -4]], B=[[0], [0], [4]],
              C=[[1, 0, 0]], D=0)
        b.connect("u.out", "plant.in")
        b.log("plant.out", "x")
    return b.load()


CASES = {
    "trivial": lambda: passthrough(Pass),
    "gain": lambda: passthrough(None),
    "msd_python": lambda: msd(True, RK4),
    "msd_builtin": lambda: msd(False, RK4),
    "msd_python_bdf": lambda: msd(True, BDF),
    "msd_builtin_bdf": lambda: msd(False, BDF),
}


def cpu():
    return time.process_time()  # user + sys of every thread of this process


def timed(model, repeat):
    model.run()  # warm-up
    best = float("inf")
    for _ in range(repeat):
        c0 = cpu()
        model.run()
        best = min(best, cpu() - c0)
    return best


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--case", choices=sorted(CASES))
    a = ap.parse_args()
    if a.case:
        CASES[a.case]().run()
        return 0
    print("load %.2f %.2f %.2f" % os.getloadavg())
    CALLS[0] = 0
    passthrough(CountingPass).run()
    calls = CALLS[0]
    py = timed(CASES["trivial"](), a.repeat)
    gain = timed(CASES["gain"](), a.repeat)
    print(f"1. outputs() calls per run: {calls}")
    print(f"   Python block run {py:.3f} s CPU, Gain run {gain:.3f} s CPU")
    print(f"   per call: {(py - gain) / calls * 1e9:.0f} ns")
    for name, s in (("rk4", ""), ("cvode-bdf", "_bdf")):
        p = timed(CASES["msd_python" + s](), a.repeat)
        c = timed(CASES["msd_builtin" + s](), a.repeat)
        print(f"2. {name}: Python block {p:.3f} s CPU, StateSpace {c:.3f} s CPU, ratio {p / c:.1f}")
    print("load %.2f %.2f %.2f" % os.getloadavg())
    return 0


if __name__ == "__main__":
    sys.exit(main())
