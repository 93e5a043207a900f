#!/usr/bin/env python3
"""CPU time of whole short processes, exactly: user + sys from wait4 (µs resolution), median of N.

For costs of a millisecond or two (start-up, a tiny run), where farm-bench's figures are too
coarse. Each command is one argument, split as a shell splits words (shlex); its output is
discarded.

    python3 bench/process_cpu.py [-n 200] 'CMD ...' ['CMD ...' ...]

Prints one line per command: the median CPU in ms and the command.
"""
import argparse
import os
import shlex
import statistics


def cpu_ms(argv, runs):
    times = []
    for _ in range(runs):
        pid = os.fork()
        if pid == 0:
            null = os.open(os.devnull, os.O_WRONLY)
            os.dup2(null, 1)
            os.dup2(null, 2)
            try:
                os.execvp(argv[0], argv)
            finally:
                os._exit(127)
        _, status, usage = os.wait4(pid, 0)
        if os.waitstatus_to_exitcode(status) != 0:
            raise SystemExit(f"process_cpu: {shlex.join(argv)} exited with status {status}")
        times.append((usage.ru_utime + usage.ru_stime) * 1000.0)
    return statistics.median(times)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("-n", type=int, default=200, help="processes per command (default 200)")
    ap.add_argument("commands", nargs="+", help="each one command line, quoted")
    args = ap.parse_args()
    for c in args.commands:
        argv = shlex.split(c)
        print(f"{cpu_ms(argv, args.n):.3f} ms  {c}", flush=True)


if __name__ == "__main__":
    main()
