"""Benchmark of the Python module (not a test): sweep speed-up on threads and on Dask, and the
overhead of m.run() against the CLI.

    PYTHONPATH=build/python /usr/bin/python3 bench/bench_python.py [--repeat 3] [--exe build/blocksim]

1. A 16-run sweep of diagrams/cobot/exp_7_3_line.xml (loop.G3 x loop.G4, 4 x 4) with jobs=1 and
   jobs=2: wall and CPU (user+sys of this process, every thread), speed-up = wall(1) / wall(2).
2. The same sweep on a Dask LocalCluster(n_workers=2, processes=True, threads_per_worker=1,
   loopback): wall (first sweep: each worker compiles the model; second: from its cache), the
   workers' CPU, speed-up over jobs=1, per-task overhead = (2 x wall - sum of run walls) / 16.
3. m.run() against `blocksim run FILE -q` on the same diagram: CPU and wall of each (the CLI's
   includes loading, compiling and writing the CSV; m.run()'s includes building the record).
Prints the load average before and after each part: the machine may be shared.
"""
import argparse
import os
import pathlib
import resource
import subprocess
import sys
import tempfile
import time

import blocksim

ROOT = pathlib.Path(__file__).resolve().parents[1]
FILE = str(ROOT / "diagrams" / "cobot" / "exp_7_3_line.xml")
GRID = {"loop.G3": [2, 5, 10, 20], "loop.G4": [0, 1, 2, 4]}
METRICS = {"l_final": "final(l_err)", "phidot_max": "max(abs(phidot1))"}


def load():
    return "load %.2f %.2f %.2f" % os.getloadavg()


def cpu():
    t = os.times()
    return t.user + t.system


def best(f, repeat):
    out = []
    for _ in range(repeat):
        c0, w0 = cpu(), time.perf_counter()
        res = f()
        out.append((time.perf_counter() - w0, cpu() - c0, res))
    return min(out, key=lambda x: x[0])


def part_threads(model, repeat):
    print(f"== 16-run sweep on threads ({load()})")
    res = {}
    for jobs in (1, 2):
        wall, c, table = best(lambda: blocksim.sweep(model, GRID, metrics=METRICS, jobs=jobs,
                                                     as_frame=False), repeat)
        assert all(table["status"] == "completed")
        res[jobs] = (wall, c, table)
        print(f"jobs={jobs}: wall {wall:.2f} s, cpu {c:.2f} s, runs' wall sum "
              f"{table['wall_s'].sum():.2f} s")
    print(f"speed-up 2 threads / 1: {res[1][0] / res[2][0]:.2f}x wall, cpu ratio "
          f"{res[2][1] / res[1][1]:.2f} ({load()})")
    return res


def part_dask(model, res, repeat):
    try:
        import distributed
    except ImportError:
        print("== Dask: distributed not installed (python3-distributed), skipped")
        return
    print(f"== the same sweep on a Dask LocalCluster of 2 worker processes ({load()})")
    with distributed.LocalCluster(n_workers=2, processes=True, threads_per_worker=1,
                                  host="127.0.0.1", dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        client.wait_for_workers(2)

        def worker_cpu():
            t = os.times()
            return t.user + t.system

        for label in ("first (each worker compiles)", "cached"):
            reps = 1 if label.startswith("first") else repeat
            w0 = sum(client.run(worker_cpu).values())
            wall, c, table = best(lambda: blocksim.sweep(model, GRID, metrics=METRICS,
                                                         client=client, as_frame=False), reps)
            wc = (sum(client.run(worker_cpu).values()) - w0) / reps
            assert all(table["status"] == "completed")
            overhead = (2 * wall - table["wall_s"].sum()) / len(table)
            print(f"{label}: wall {wall:.2f} s, client cpu {c:.2f} s, workers' cpu {wc:.2f} s, "
                  f"speed-up over jobs=1 {res[1][0] / wall:.2f}x, per-task overhead "
                  f"{overhead * 1000:.0f} ms")
        print(f"compiles per worker: {sorted(n for _, n in client.run(blocksim._sweep.worker_info).values())}"
              f" ({load()})")


def part_cli(exe, repeat):
    print(f"== m.run() against the CLI on exp_7_3_line ({load()})")
    m = blocksim.load(FILE)
    wall, c, r = best(lambda: m.run(), repeat)
    print(f"m.run(): wall {wall:.3f} s, cpu {c:.3f} s (engine's own wall {r.stats['wall_seconds']:.3f} s)")
    wall_l, c_l, _ = best(lambda: blocksim.load(FILE).run(), repeat)
    print(f"blocksim.load() + run(): wall {wall_l:.3f} s, cpu {c_l:.3f} s")
    with tempfile.TemporaryDirectory() as d:
        walls, cpus = [], []
        for _ in range(repeat):
            r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
            w0 = time.perf_counter()
            subprocess.run([exe, "run", FILE, "-q", "--out", d], check=True)
            walls.append(time.perf_counter() - w0)
            r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpus.append(r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime)
        print(f"blocksim run -q: wall {min(walls):.3f} s, cpu {min(cpus):.3f} s ({load()})")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--exe", default=str(ROOT / "build" / "blocksim"))
    args = ap.parse_args()
    print(f"blocksim {blocksim.__version__}, {os.cpu_count()} cpus, python {sys.version.split()[0]}")
    model = blocksim.load(FILE)
    res = part_threads(model, args.repeat)
    part_dask(model, res, args.repeat)
    part_cli(args.exe, args.repeat)


if __name__ == "__main__":
    main()
