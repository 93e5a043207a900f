"""The resize law: the printed (6.5) against the damped one over a G3 x G4 grid.

    PYTHONPATH=build/python python3 examples/python/resize_law_damping.py [--out DIR] [--jobs N] [--quick]

diagrams/cobot/exp_7_3_line_resize_damping.xml runs the E-7.3L closed loop twice: `printed`
with (6.5) alone, dE'' = (G3/L^2) dE, whose size error is an undamped oscillation in s
(SPEC 2.12, Fig 7.11), and `damped` with the extra term (G4/L) dE'. One blocksim.sweep over
G3 x G4 (one compiled model, the runs on threads) gives, per point, the distance pushed after
which the size error |l - l_ref| stays below 1 mm: settle(l_err, 0.001) times the push speed
U1 (m/s). The printed law never settles (NaN: the heat map's G4 = 0 column, "not in 2 m"). Writes
resize_law_heatmap.png (the distance over the grid) and resize_law_curves.png (l(s) of the
printed law and of the damped law at a few G4 for G3 = 10).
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
TOL = 0.001  # m, the size error band


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=".", help="directory for the PNGs")
    ap.add_argument("--jobs", type=int, default=2, help="threads (0: one per core)")
    ap.add_argument("--quick", action="store_true", help="a 2 x 2 grid over 12 s (for the tests)")
    args = ap.parse_args()

    m = blocksim.load(ROOT / "diagrams/cobot/exp_7_3_line_resize_damping.xml")
    U = m.params["damped.U1"]  # push speed, m/s (U1 = U2: constant)
    assert U == m.params["damped.U2"]
    if args.quick:
        G3, G4, t_end = [20, 40], [0, 10], 12.0
    else:
        G3, G4, t_end = [2.5, 5, 10, 20, 40], [0, 1, 2, 4, 6, 8, 12, 16], None
    metrics = {"d_damped": f"settle(l_err_damped, {TOL}) * {U}",
               "d_printed": f"settle(l_err_printed, {TOL}) * {U}",
               "max_err_printed": "max(abs(l_err_printed))"}
    table, runs = blocksim.sweep(m, {"G3": G3, "G4": G4}, metrics=metrics, jobs=args.jobs,
                                 t_end=t_end, runs=True, as_frame=False)
    assert all(table["status"] == "completed"), table["message"]

    # Heat map: rows G3, columns G4 (grid order: the last axis, G4, varies fastest).
    d = table["d_damped"].reshape(len(G3), len(G4))
    pushed = U * runs[0].t[-1]  # m, the whole push
    fig, ax = plt.subplots(figsize=(8, 4.8))
    masked = np.ma.masked_invalid(d)
    cmap = plt.get_cmap("viridis").copy()
    cmap.set_bad("0.85")
    im = ax.imshow(masked, origin="lower", aspect="auto", cmap=cmap)
    for i in range(len(G3)):
        for j in range(len(G4)):
            ax.text(j, i, f"not in\n{pushed:g} m" if np.isnan(d[i, j]) else f"{d[i, j]:.2f}", ha="center",
                    va="center", fontsize=8, color="black" if np.isnan(d[i, j]) else "white")
    ax.set_xticks(range(len(G4)), [f"{g:g}" + (" (6.5)" if g == 0 else "") for g in G4])
    ax.set_yticks(range(len(G3)), [f"{g:g}" for g in G3])
    ax.set_xlabel("G4 (damping gain; 0 = the printed law (6.5))")
    ax.set_ylabel("G3")
    ax.set_title(f"Distance pushed [m] after which |l - l_ref| < {TOL * 1000:g} mm")
    fig.colorbar(im, ax=ax, label="distance [m]")
    os.makedirs(args.out, exist_ok=True)
    heat = os.path.join(args.out, "resize_law_heatmap.png")
    fig.savefig(heat, dpi=100, bbox_inches="tight")
    plt.close(fig)

    # Overlaid l(s): the printed law and the damped one at each G4, for one G3.
    g3 = 10 if 10 in G3 else G3[0]
    fig, ax = plt.subplots(figsize=(8, 4.8))
    first = True
    for row, r in zip(table, runs):
        if row["G3"] != g3:
            continue
        dist = U * r.t
        if first:
            ax.plot(dist, r["l_printed"], color="#d62728", lw=2, label=f"printed (6.5), G3 = {g3:g}")
            first = False
        if row["G4"] > 0:
            ax.plot(dist, r["l_damped"], lw=1.2, label=f"damped, G4 = {row['G4']:g}")
    l_ref = m.params["damped.l_ref"]
    ax.axhspan(l_ref - TOL, l_ref + TOL, color="0.8", label="l_ref +- 1 mm")
    ax.set_xlabel("distance pushed [m]")
    ax.set_ylabel("l [m]")
    ax.set_title(f"Size l(s) over the push, G3 = {g3:g}")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    curves = os.path.join(args.out, "resize_law_curves.png")
    fig.savefig(curves, dpi=100, bbox_inches="tight")
    plt.close(fig)

    for row in table:
        print(f"G3 = {row['G3']:5g}  G4 = {row['G4']:5g}  settles after {row['d_damped']:.3f} m"
              f"  (printed: {row['d_printed']:.3f} m, max error {row['max_err_printed'] * 1000:.1f} mm)")
    print(f"wrote {heat}, {curves}")


if __name__ == "__main__":
    main()
