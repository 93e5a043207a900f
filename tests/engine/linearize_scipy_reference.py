"""Reference values for the sampled-data case of tests/engine/linearize_test.cpp, computed by
scipy.signal.cont2discrete (printed as C++ initialisers, pasted into the test).

The diagram: a continuous plant x' = Ap x + Bp v, y = Cp x, its error e = r - y sampled by a
ZeroOrderHold every H, a discrete PI controller xc+ = xc + H e, v = Ki xc + Kp e (held). With
the plant's exact ZOH discretisation (Phi, Gamma) over one period, the model of the loop at the
sample instants, state [x; xc], input r, output y, is

    A = [[Phi - Kp Gamma Cp, Ki Gamma], [-H Cp, 1]],  B = [[Kp Gamma], [H]],  C = [Cp, 0], D = 0.
"""
import numpy as np
from scipy import signal

Ap = np.array([[0.0, 1.0], [-2.0, -0.7]])
Bp = np.array([[0.0], [1.0]])
Cp = np.array([[1.0, 0.0]])
H, Kp, Ki = 0.1, 0.8, 2.5

Phi, Gamma, _, _, _ = signal.cont2discrete((Ap, Bp, Cp, np.zeros((1, 1))), H, method="zoh")
A = np.block([[Phi - Kp * Gamma @ Cp, Ki * Gamma], [-H * Cp, np.ones((1, 1))]])
B = np.vstack([Kp * Gamma, [[H]]])

for name, M in (("A", A), ("B", B)):
    print(f"  {name} << " + ", ".join(repr(float(v)) for v in M.ravel()) + ";")
