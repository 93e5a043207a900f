"""Reference values for tests/engine/linearize_linear_test.cpp computed by scipy.signal.

For each linear diagram of tests/data/linearize/ (chain, feedback, discrete_loop,
sampled_loop) the model is written here by hand, as the test writes it, from the blocks'
realisations (TransferFcn and DiscreteTransferFcn in controllable canonical form, as tf2ss);
sampled_loop's plant is discretised with cont2discrete (zero-order hold) and closed through
the sampled controller. For each: ss2tf's numerator and denominator, the zeros and poles
(roots of them), the DC gain, and the frequency response at the grid w (freqresp; dfreqresp
for the discrete ones, evaluated as C (zI - A)^-1 B + D in 50-digit arithmetic, see
lti_scipy_reference.py for why).

Prints "name rows cols v0 v1 ..." per quantity (row-major, repr floats); the test pastes them.
Run: python3 tests/engine/linearize_linear_reference.py
"""
import warnings

import mpmath
import numpy as np
from scipy import signal

warnings.simplefilter("ignore", signal.BadCoefficients)
mpmath.mp.dps = 50

w = np.array([0.01, 0.3, 1.0, 2.0, 5.0, 20.0])
h = 0.1


def emit(name, M):
    M = np.atleast_2d(np.asarray(M, dtype=float))
    print(name, M.shape[0], M.shape[1], " ".join(repr(float(v)) for v in M.ravel()))


def emit_complex(name, v):
    v = np.asarray(v, dtype=complex)
    emit(name + "_re", v.real.reshape(1, -1))
    emit(name + "_im", v.imag.reshape(1, -1))


def sort_roots(r):
    r = np.asarray(r, dtype=complex)
    return r[np.lexsort((r.imag, np.abs(r)))]


def discrete_freqresp(A, B, C, D, w, h):
    n = A.shape[0]
    out = []
    for wk in w:
        z = mpmath.exp(1j * mpmath.mpf(wk) * h)
        M = mpmath.matrix(n, n)
        for i in range(n):
            for j in range(n):
                M[i, j] = (z if i == j else 0) - mpmath.mpf(A[i, j])
        x = mpmath.lu_solve(M, mpmath.matrix([mpmath.mpf(b) for b in B[:, 0]]))
        g = sum(mpmath.mpf(C[0, i]) * x[i] for i in range(n)) + mpmath.mpf(D[0, 0])
        out.append(complex(g))
    return np.array(out)


def model(name, A, B, C, D, dt=0.0):
    num, den = signal.ss2tf(A, B, C, D)
    num = num[0]
    # ss2tf leaves rounding noise where a leading coefficient is zero: drop it.
    while len(num) > 1 and abs(num[0]) < 1e-12 * np.max(np.abs(num)):
        num = num[1:]
    emit(name + "_num", num.reshape(1, -1))
    emit(name + "_den", den.reshape(1, -1))
    emit_complex(name + "_zeros", sort_roots(np.roots(num)))
    emit_complex(name + "_poles", sort_roots(np.roots(den)))
    if dt == 0.0:
        emit(name + "_dc", [[np.polyval(num, 0.0) / np.polyval(den, 0.0)]])
        _, H = signal.freqresp((A, B, C, D), w=w)
    else:
        emit(name + "_dc", [[np.polyval(num, 1.0) / np.polyval(den, 1.0)]])
        H = discrete_freqresp(A, B, C, D, w, dt)
    emit_complex(name + "_H", H)


emit("w", w.reshape(1, -1))

# chain: states tf (2), ss (1)
A = np.array([[-2.0, -5.0, 0.0], [1.0, 0.0, 0.0], [1.0, 4.0, -3.0]])
B = np.array([[2.0], [0.0], [0.0]])
C = np.array([[0.5, 2.0, 2.0]])
D = np.array([[0.3]])
model("chain", A, B, C, D)

# feedback: states plant (2), sensor (1)
A = np.array([[-1.0, 0.0, -4.0], [1.0, 0.0, 0.0], [0.0, 10.0, -10.0]])
B = np.array([[4.0], [0.0], [0.0]])
C = np.array([[0.0, 1.0, 0.0]])
D = np.array([[0.0]])
model("feedback", A, B, C, D)

# discrete_loop: states dtf (2), d (1)
A = np.array([[0.6, -0.1, -1.0], [1.0, 0.0, 0.0], [0.5, 0.2, 0.0]])
B = np.array([[1.0], [0.0], [0.0]])
C = np.array([[0.5, 0.2, 0.0]])
D = np.array([[0.0]])
model("discrete_loop", A, B, C, D, h)

# sampled_loop: the plant 1/(s + 1) by cont2discrete, then x[k+1] = Ad x + Bd c,
# c[k+1] = 2 (r - x); states plant (1), c (1)
Ad, Bd, _, _, _ = signal.cont2discrete((np.array([[-1.0]]), np.array([[1.0]]),
                                        np.array([[1.0]]), np.array([[0.0]])), h, method="zoh")
emit("sampled_plant_Ad", Ad)
emit("sampled_plant_Bd", Bd)
A = np.array([[Ad[0, 0], Bd[0, 0]], [-2.0, 0.0]])
B = np.array([[0.0], [2.0]])
C = np.array([[1.0, 0.0]])
D = np.array([[0.0]])
model("sampled_loop", A, B, C, D, h)
