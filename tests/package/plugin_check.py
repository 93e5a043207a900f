"""The closed form of examples/plugin/motor_friction.xml against a run of it.
Usage: plugin_check.py csv RUN.csv | plugin_check.py python DIAGRAM PLUGIN

The diagram drives DcMotorSpeed (K = 2, tau = 0.05 s, w0 = 1 rad/s) with U = 12 V and feeds
its speed to SmoothFriction (Fc = 0.5 N, b = 0.02 N s/m, v_s = 5 m/s):
  w(t) = K U + (w0 - K U) exp(-t / tau),   F = Fc tanh(w / v_s) + b w.
Tolerance 1e-6 absolute on w (~24 rad/s) and F: CVODE-BDF at rtol 1e-10, atol 1e-12 keeps the
global error of this stable first-order decay well below it, and any wrong parameter, sign or
wiring moves w or F by more than 1e-3 somewhere on the grid."""
import csv, math, sys

K, TAU, W0, U, FC, B, VS = 2.0, 0.05, 1.0, 12.0, 0.5, 0.02, 5.0
TOL = 1e-6


def check(t, w, f):
    if len(t) != 51:
        sys.exit(f"expected 51 rows (t = 0 .. 0.5 by 0.01), got {len(t)}")
    worst = 0.0
    for ti, wi, fi in zip(t, w, f):
        we = K * U + (W0 - K * U) * math.exp(-ti / TAU)
        fe = FC * math.tanh(we / VS) + B * we
        worst = max(worst, abs(wi - we), abs(fi - fe))
        if abs(wi - we) > TOL or abs(fi - fe) > TOL:
            sys.exit(f"t = {ti}: w = {wi!r} (closed form {we!r}), F = {fi!r} (closed form {fe!r})")
    print(f"{len(t)} rows within {TOL} of the closed form (largest difference {worst:.3g})")


if sys.argv[1] == "csv":
    with open(sys.argv[2]) as fh:
        rows = list(csv.DictReader(fh))
    check([float(r["t"]) for r in rows], [float(r["w"]) for r in rows],
          [float(r["F"]) for r in rows])
else:
    import blocksim
    m = blocksim.load(sys.argv[2], plugins=[sys.argv[3]])
    r = m.run()
    check(list(r["t"]), list(r["w"]), list(r["F"]))
    sheet = blocksim.doc("DcMotorSpeed", plugins=[sys.argv[3]])["text"]
    if "tau w' = K u - w" not in sheet:
        sys.exit("blocksim.doc(..., plugins=...) lacks the equation:\n" + sheet)
    if not any(d["type"] == "SmoothFriction" for d in blocksim.blocks(plugins=sys.argv[3])):
        sys.exit("blocksim.blocks(plugins=...) does not list SmoothFriction")
    try:  # another model, without the plugin: its types are not there
        blocksim.load(sys.argv[2])
        sys.exit("a model loaded without plugins= knows the plugin's types")
    except blocksim.DiagramError as e:
        if "unknown block type 'DcMotorSpeed'" not in str(e):
            raise
    print("python: plugins= loads the plugin for that model only")
