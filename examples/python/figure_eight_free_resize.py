"""A new experiment built in code: a figure-eight user path with free resize on two wheels.

    PYTHONPATH=build/python python3 examples/python/figure_eight_free_resize.py [--out DIR]

Not in the dissertation. blocksim.Builder assembles the chapter-5 kinematics (Fig 5.1) fed by
a user path of the workspace reference (Fig 5.2) and the free-resize reference (Fig 5.3): the
centre runs a figure eight of two circles of radius r (counter-clockwise, then clockwise, with a
common tangent at the origin; the orientation theta stays 0), wheel 1 expands by 80 mm during
the first loop and wheel 2 by 60 mm during the second, wheel 3 keeps the base size. The diagram
is saved as figure_eight_free_resize.xml next to the PNG; it includes the subsystems from
diagrams/cobot by absolute path, which the loader allows through BLOCKSIM_PATH (set here; from
the shell: BLOCKSIM_PATH=diagrams/cobot blocksim run DIR/figure_eight_free_resize.xml).
Writes figure_eight.png (the paths and the sizes l_i(s)) and prints how far each integrated wheel
path strays from its reference and each size from its reference.
"""
import argparse
import math
import os
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import blocksim  # noqa: E402

COBOT = pathlib.Path(__file__).resolve().parents[2] / "diagrams" / "cobot"
COLORS = {1: "#1f77b4", 2: "#d62728", 3: "#2ca02c"}


def figure_eight(r):
    """R(s) of two circles of radius r joined at the origin (s is the arc length: |T| = 1), as
    the three comma-separated expressions WorkspaceReference reads; T = dR/ds and
    kN = d2R/ds2 are derived from it by automatic differentiation."""
    P = repr(2 * math.pi * r)  # one loop
    r = repr(r)
    sgn = f"(s<{P}?1:-1)"
    return f"{r}*sin(s/{r}), {sgn}*{r}*(1-cos(s/{r})), 0"


def build(r=0.6, U=0.5, l0=0.2):
    loop = 2 * math.pi * r
    R = figure_eight(r)
    b = blocksim.Builder("figure_eight_free_resize", title="Figure eight with free resize",
                         t_end=2 * loop / U, solver="rk4", step=0.001, output_step=0.01)
    b.add("arc", "ArcLengthSource", U=U)
    b.subsystem("ws", file=COBOT / "fig_5_2_workspace_reference.xml", path="user",
                R_user=R, check_range=[0, 2 * loop])
    b.subsystem("rs", file=COBOT / "fig_5_3_resize_reference.xml", l0=l0,
                s0_1=0.25 * loop, w_1=0.5 * loop, dl_1=0.08,
                s0_2=1.25 * loop, w_2=0.5 * loop, dl_2=0.06)
    b.subsystem("kin", file=COBOT / "fig_5_1_kinematics.xml")
    b.connect("arc.s", "ws.s").connect("arc.s", "rs.s").connect("arc.U", "kin.U")
    for p in ("R", "T", "kN"):
        b.connect(f"ws.{p}", f"kin.{p}")
    for i in (1, 2, 3):
        for p in ("E", "dE", "ddE"):
            b.connect(f"rs.{p}{i}", f"kin.{p}{i}")
    b.log("arc.s", "s").log("kin.X", "X").log("kin.Y", "Y").log("kin.theta", "theta")
    for i in (1, 2, 3):
        for p in ("x", "y", "x{}_ref", "y{}_ref", "l", "phi"):
            name = p.format(i) if "{}" in p else f"{p}{i}"
            b.log(f"kin.{name}", name)
        b.log(f"rs.E{i}", f"E{i}")
    return b


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=".", help="directory for the diagram and the PNG")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    os.environ["BLOCKSIM_PATH"] = os.pathsep.join(
        [str(COBOT)] + [p for p in os.environ.get("BLOCKSIM_PATH", "").split(os.pathsep) if p])

    m = build().load(os.path.join(args.out, "figure_eight_free_resize.xml"))
    r = m.run()
    s = r["s"]

    fig, (ax, bx) = plt.subplots(1, 2, figsize=(14, 5.5), gridspec_kw={"width_ratios": [1.3, 1]})
    ax.plot(r["X"], r["Y"], color="black", lw=3, label="centre [X, Y]")
    for i in (1, 2, 3):
        ax.plot(r[f"x{i}"], r[f"y{i}"], color=COLORS[i], lw=1.2, label=f"wheel {i} (integrated)")
        ax.plot(r[f"x{i}_ref"][::40], r[f"y{i}_ref"][::40], "x", color=COLORS[i], ms=4,
                label=f"wheel {i} reference")
    for k in range(0, r.rows, 150):
        px = [r[f"x{i}"][k] for i in (1, 2, 3, 1)]
        py = [r[f"y{i}"][k] for i in (1, 2, 3, 1)]
        ax.plot(px, py, "--", color="0.5", lw=0.7, label="robot outline" if k == 0 else None)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("Figure eight (r = 0.6 m), free resize of wheels 1 and 2")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    ax.grid(alpha=0.3)
    for i in (1, 2, 3):
        bx.plot(s, r[f"l{i}"], color=COLORS[i], label=f"l{i} (simulated)")
        bx.plot(s[::40], r[f"E{i}"][::40, 0], "x", color=COLORS[i], ms=4, label=f"l{i} reference")
    bx.axvline(s[-1] / 2, color="0.6", lw=0.8, ls=":")
    bx.text(s[-1] / 2, bx.get_ylim()[1], " second loop", va="top", fontsize=8, color="0.4")
    bx.set_xlabel("s [m]")
    bx.set_ylabel("l_i [m]")
    bx.set_title("Wheel distances")
    bx.legend(fontsize=7)
    bx.grid(alpha=0.3)
    png = os.path.join(args.out, "figure_eight.png")
    fig.savefig(png, dpi=100, bbox_inches="tight")

    for i in (1, 2, 3):
        dev = np.max(np.hypot(r[f"x{i}"] - r[f"x{i}_ref"], r[f"y{i}"] - r[f"y{i}_ref"]))
        size = np.max(np.abs(r[f"l{i}"] - r[f"E{i}"][:, 0]))
        print(f"wheel {i}: max |r - r_ref| = {dev:.3g} m, max |l - l_ref| = {size:.3g} m, "
              f"largest size {np.max(r[f'l{i}']):.4f} m")
    print(f"wrote {png} ({r.rows} rows, s to {s[-1]:.4f} m)")


if __name__ == "__main__":
    main()
