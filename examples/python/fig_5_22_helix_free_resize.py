"""Fig. 5.22 from Python: the helix with free resize, centre and wheel paths.

    PYTHONPATH=build/python python3 examples/python/fig_5_22_helix_free_resize.py [--out DIR]

Runs diagrams/cobot/exp_5_4_3_helix_free_resize.xml (E-5.4.3, SPEC 5.3) through the module and
draws what the diagram's <figure id="fig_5_22"> declares: the centre path, each wheel's path
integrated from its steering rate (lines), the reference wheel positions (crosses), the wheel
tangents (arrows) and the robot outline (dashed). Wheel 1 expands from s = 2.375 m and wheel 3
from s = 4.75 m, both returning to the base size (SPEC Fig 5.22). Prints the largest distance
between an integrated wheel path and its reference (the figure's claim: they coincide).
"""
import argparse
import os
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import blocksim  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
COLORS = {1: "#1f77b4", 2: "#d62728", 3: "#2ca02c"}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=".", help="directory for the PNG")
    args = ap.parse_args()

    m = blocksim.load(ROOT / "diagrams/cobot/exp_5_4_3_helix_free_resize.xml")
    r = m.run()
    s = r["s"]

    fig, ax = plt.subplots(figsize=(9, 8))
    ax.plot(r["X"], r["Y"], color="black", lw=3, label="centre [X, Y]")
    for i in (1, 2, 3):
        x, y = r[f"x{i}"], r[f"y{i}"]
        ax.plot(x, y, color=COLORS[i], lw=1.2, label=f"wheel {i} (integrated)")
        ax.plot(r[f"x{i}_ref"][::25], r[f"y{i}_ref"][::25], "x", color=COLORS[i], ms=5,
                label=f"wheel {i} reference")
        phi = r[f"phi{i}"]
        k = slice(None, None, 100)
        ax.quiver(x[k], y[k], np.cos(phi[k]), np.sin(phi[k]), color=COLORS[i], angles="xy",
                  scale_units="xy", scale=1 / 0.05, width=0.003,
                  label="wheel tangents" if i == 1 else None)
    for k in range(0, r.rows, 200):
        px = [r["x1"][k], r["x2"][k], r["x3"][k], r["x1"][k]]
        py = [r["y1"][k], r["y2"][k], r["y3"][k], r["y1"][k]]
        ax.plot(px, py, "--", color="0.4", lw=0.8, label="robot outline" if k == 0 else None)
    for i, s0 in ((1, 2.375), (3, 4.75)):  # where each expansion starts (SPEC Fig 5.22)
        j = int(np.searchsorted(s, s0))
        ax.annotate(f"wheel {i} expands (s = {s0} m)", (r[f"x{i}"][j], r[f"y{i}"][j]),
                    xytext=(10, 10), textcoords="offset points", color=COLORS[i], fontsize=9,
                    arrowprops=dict(arrowstyle="->", color=COLORS[i]))
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("Fig. 5.22  Helix with free resize: centre and wheel paths")
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1))
    ax.grid(alpha=0.3)
    os.makedirs(args.out, exist_ok=True)
    png = os.path.join(args.out, "fig_5_22.png")
    fig.savefig(png, dpi=100, bbox_inches="tight")

    dev = max(float(np.max(np.hypot(r[f"x{i}"] - r[f"x{i}_ref"], r[f"y{i}"] - r[f"y{i}_ref"])))
              for i in (1, 2, 3))
    print(f"wrote {png}; max |r_i - r_i,ref| = {dev:.3g} m over {r.rows} rows, s to {s[-1]:.4f} m")


if __name__ == "__main__":
    main()
