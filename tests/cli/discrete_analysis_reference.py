"""Reference values for tests/cli/discrete_analysis_cli_test.cpp: the frequency response of two
discrete closed loops (sample time h = 0.1 s) at z = exp(j w h), on the grid of `--w -1:1.4:5`
(w = 10^(-1 + 0.6 k), k = 0..4), from their transfer functions in z written by hand:

  tests/data/linearize/discrete_loop.xml  T(z) = (0.5 z^2 + 0.2 z) / (z^3 - 0.6 z^2 + 0.6 z + 0.2)
  tests/data/bode/sampled_pi.xml          T(z) = (1 - a)(0.8 z - 0.6) / ((z - 1)(z - a) + (1 - a)(0.8 z - 0.6)),
                                          a = exp(-h)

evaluated in 50-digit arithmetic (mpmath). When scipy is importable the same numbers are
checked against scipy.signal.dfreqresp of those polynomials (to 1e-12: its double-precision
polynomial evaluation) before they are printed.

Prints one line per loop, "name re0 im0 re1 im1 ...", repr floats.
"""
import mpmath

mpmath.mp.dps = 50
h = mpmath.mpf("0.1")
w = [mpmath.power(10, mpmath.mpf(-1) + mpmath.mpf("0.6") * k) for k in range(5)]
a = mpmath.exp(-h)


def polyval(c, z):
    v = mpmath.mpc(0)
    for x in c:
        v = v * z + x
    return v


loops = {
    "discrete_loop": ([mpmath.mpf("0.5"), mpmath.mpf("0.2"), 0],
                      [1, mpmath.mpf("-0.6"), mpmath.mpf("0.6"), mpmath.mpf("0.2")]),
    # (1 - a)(0.8 z - 0.6) over z^2 - (1 + a) z + a + (1 - a)(0.8 z - 0.6)
    "sampled_pi": ([(1 - a) * mpmath.mpf("0.8"), -(1 - a) * mpmath.mpf("0.6")],
                   [1, -(1 + a) + (1 - a) * mpmath.mpf("0.8"), a - (1 - a) * mpmath.mpf("0.6")]),
}

for name, (num, den) in loops.items():
    H = []
    for wk in w:
        z = mpmath.exp(mpmath.mpc(0, 1) * wk * h)
        H.append(polyval(num, z) / polyval(den, z))
    try:
        import numpy as np
        from scipy import signal
        _, Hs = signal.dfreqresp(([float(x) for x in num], [float(x) for x in den], float(h)),
                                 w=np.array([float(wk) for wk in w]) * float(h))
        for hm, hs in zip(H, Hs):
            assert abs(complex(hm) - hs) <= 1e-12 * abs(complex(hm)), (name, hm, hs)
    except ImportError:
        pass
    print(name, " ".join(repr(float(v.real)) + " " + repr(float(v.imag)) for v in H))
