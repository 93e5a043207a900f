#!/usr/bin/env python3
"""CPU time of whole processes (user + sys from wait4, µs resolution), median of N runs.

Each command is one argument, split as a shell splits words (shlex); its output is discarded.
A command may start with VAR=value words (set in its environment only).

    python3 bench/process_cpu.py [-n 200] 'CMD ...' ['CMD ...' ...]
        one line per command: the median CPU in ms and the command (for costs of a
        millisecond or two: start-up, a tiny run)

    python3 bench/process_cpu.py [-n 5] [--warmup 1] --vs 'CMD_B' 'CMD_A'
        A and B in turn (A B A B ..., after the warm-up runs of each), the ratio A/B taken
        pair by pair so that a drift of the machine's speed hits both alike; prints
            A cpu s   MIN MEDIAN MAX
            B cpu s   MIN MEDIAN MAX
            A/B cpu   MIN MEDIAN MAX
            A/B wall  MIN MEDIAN MAX
        and exits 1 when a command exits non-zero. Quote the median.
"""
import argparse
import os
import shlex
import statistics
import time


def split(command):
    argv = shlex.split(command)
    env = dict(os.environ)
    while argv and "=" in argv[0] and not argv[0].startswith("="):
        name, value = argv.pop(0).split("=", 1)
        env[name] = value
    if not argv:
        raise SystemExit(f"process_cpu: no command in {command!r}")
    return argv, env


def run(argv, env):
    """One run: (cpu seconds, wall seconds)."""
    t0 = time.monotonic()
    # posix_spawn (vfork-like): the child's CPU is the program's, not a copy of this process
    pid = os.posix_spawnp(argv[0], argv, env,
                          file_actions=[(os.POSIX_SPAWN_OPEN, 1, os.devnull, os.O_WRONLY, 0),
                                        (os.POSIX_SPAWN_DUP2, 1, 2)])
    _, status, usage = os.wait4(pid, 0)
    wall = time.monotonic() - t0
    if os.waitstatus_to_exitcode(status) != 0:
        raise SystemExit(f"process_cpu: {shlex.join(argv)} exited with status "
                         f"{os.waitstatus_to_exitcode(status)}")
    return usage.ru_utime + usage.ru_stime, wall


def row(label, values, digits):
    print(f"{label:<10}{min(values):12.{digits}f}{statistics.median(values):12.{digits}f}"
          f"{max(values):12.{digits}f}", flush=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("-n", type=int, default=None,
                    help="runs per command (default 200; with --vs 5 pairs)")
    ap.add_argument("--warmup", type=int, default=1, help="with --vs: runs not counted, first")
    ap.add_argument("--vs", metavar="CMD_B", help="the baseline command, run in turn with CMD_A")
    ap.add_argument("commands", nargs="+", help="each one command line, quoted")
    args = ap.parse_args()
    if args.vs is None:
        for c in args.commands:
            argv, env = split(c)
            ms = [run(argv, env)[0] * 1000.0 for _ in range(args.n or 200)]
            print(f"{statistics.median(ms):.3f} ms  {c}", flush=True)
        return
    if len(args.commands) != 1:
        raise SystemExit("process_cpu: --vs takes one command A")
    a, b = split(args.commands[0]), split(args.vs)
    for _ in range(args.warmup):
        run(*a)
        run(*b)
    ca, cb, rc, rw = [], [], [], []
    for _ in range(args.n or 5):
        (xa, wa), (xb, wb) = run(*a), run(*b)
        ca.append(xa)
        cb.append(xb)
        rc.append(xa / xb if xb > 0 else float("nan"))
        rw.append(wa / wb if wb > 0 else float("nan"))
    print(f"{'':<10}{'min':>12}{'median':>12}{'max':>12}")
    row("A cpu s", ca, 3)
    row("B cpu s", cb, 3)
    row("A/B cpu", rc, 4)
    row("A/B wall", rw, 4)


if __name__ == "__main__":
    main()
