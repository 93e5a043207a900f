"""Reference values for tests/engine/lti_test.cpp computed by scipy.signal.

Prints one line per quantity, "name rows cols v0 v1 ..." (row-major, repr floats), for a fixed
4-state, 2-input, 2-output model: the model itself, the frequency grid, the frequency response
of every channel (ss2tf, then freqresp), the ZOH discretisation (cont2discrete), the discrete
frequency response of every channel, the zeros, poles and DC gain of channel (0, 0) (ss2zpk;
the gain from the transfer function at s = 0).

The discrete frequency response is C (zI - Ad)^-1 Bd + D evaluated in 50-digit arithmetic
(mpmath) on cont2discrete's Ad, Bd: scipy's own route (ss2tf, then dfreqresp) evaluates the
transfer function's polynomials near z = 1, where the poles of a finely sampled model cluster,
and loses digits there (2e-10 relative at w = 0.01 for this model).
"""
import warnings

import mpmath
import numpy as np
from scipy import signal

# ss2tf of a model with D = 0 leaves a numerator leading coefficient near zero: scipy warns.
warnings.simplefilter("ignore", signal.BadCoefficients)
mpmath.mp.dps = 50

A = np.array([[-1.0, 2.0, 0.5, 0.0],
              [-3.0, -0.4, 1.0, 0.2],
              [0.3, -0.7, -2.0, 1.5],
              [0.0, 0.6, -1.2, -0.9]])
B = np.array([[1.0, 0.0], [0.5, -1.0], [0.0, 2.0], [-0.3, 0.4]])
C = np.array([[1.0, 0.0, -0.5, 0.2], [0.0, 1.5, 0.3, -1.0]])
D = np.array([[0.0, 0.1], [0.2, 0.0]])
h = 0.05
w = np.array([0.01, 0.1, 0.5, 1.0, 2.0, 3.3, 10.0, 50.0])


def emit(name, M):
    M = np.atleast_2d(np.asarray(M, dtype=float))
    print(name, M.shape[0], M.shape[1], " ".join(repr(float(v)) for v in M.ravel()))


def emit_complex(name, v):
    v = np.asarray(v)
    emit(name + "_re", v.real.reshape(1, -1))
    emit(name + "_im", v.imag.reshape(1, -1))


emit("A", A)
emit("B", B)
emit("C", C)
emit("D", D)
emit("h", [[h]])
emit("w", w.reshape(1, -1))

Ad, Bd, Cd, Dd, _ = signal.cont2discrete((A, B, C, D), h, method="zoh")
emit("Ad", Ad)
emit("Bd", Bd)


def discrete_response(wk):
    z = mpmath.exp(mpmath.mpc(0, 1) * mpmath.mpf(float(wk)) * mpmath.mpf(h))
    M = z * mpmath.eye(4) - mpmath.matrix(Ad.tolist())
    G = mpmath.matrix(Cd.tolist()) * mpmath.inverse(M) * mpmath.matrix(Bd.tolist()) + mpmath.matrix(Dd.tolist())
    return np.array([[complex(G[i, j]) for j in range(G.cols)] for i in range(G.rows)])


Gd_all = [discrete_response(wk) for wk in w]
for j in range(B.shape[1]):
    num, den = signal.ss2tf(A, B, C, D, input=j)
    for i in range(C.shape[0]):
        _, G = signal.freqresp((num[i], den), w)
        emit_complex(f"G_{i}_{j}", G)
        emit_complex(f"Gd_{i}_{j}", np.array([g[i, j] for g in Gd_all]))
        if i == 0 and j == 0:
            emit("dcgain_0_0", [[np.polyval(num[i], 0.0) / np.polyval(den, 0.0)]])

z, p, k = signal.ss2zpk(A, B[:, :1], C[:1, :], D[:1, :1])
emit_complex("zeros_0_0", z)
emit_complex("poles", p)
