"""Model.trim: operating points of a pendulum against the closed form, and a trim that has
no solution (tests/data/trim/)."""
import math
import os

import pytest

import blocksim

DATA = os.path.join(os.path.dirname(__file__), "..", "..", "tests", "data", "trim")
M, L, G = 0.5, 0.8, 9.81
# Newton stops at |f| <= 1e-12; the states' error is |f| over the Jacobian's smallest singular
# value (~1 here): 1e-10 leaves margin.
TOL = 1e-10


def test_pendulum_held_at_pi_over_4():
    m = blocksim.load(os.path.join(DATA, "pendulum.xml"))
    op = m.trim(inputs=["tau.out"], fix_states={"theta": "pi/4"}, outputs=["acc.out"])
    assert op["converged"]
    assert op["method"] == "kinsol"
    assert abs(op["inputs"]["tau.out"] - M * G * L * math.sin(math.pi / 4)) < TOL
    assert op["states"]["theta"] == [math.pi / 4]
    assert abs(op["states"]["omega"][0]) < TOL
    assert abs(op["outputs"]["acc.out"]) < 1e-9


def test_first_order_with_its_output_fixed():
    m = blocksim.load(os.path.join(DATA, "first_order.xml"))
    op = m.trim(inputs="u.out", fix_outputs={"y.out": 2})
    assert op["converged"]
    assert abs(op["inputs"]["u.out"] - 0.5) < TOL


def test_no_solution_is_reported_not_raised():
    m = blocksim.load(os.path.join(DATA, "drift.xml"))
    op = m.trim(inputs=["u.out"])
    assert not op["converged"]
    assert abs(op["residual"] - 1.0) < 1e-12
    assert op["worst"][0] == "d/dt x.x = 1"


def test_a_fix_that_names_nothing():
    m = blocksim.load(os.path.join(DATA, "pendulum.xml"))
    with pytest.raises(blocksim.DiagramError, match="no block 'nosuch'"):
        m.trim(inputs=["tau.out"], fix_states={"nosuch": 0})
    with pytest.raises(ValueError, match="is not a value"):
        m.trim(inputs=["tau.out"], fix_states={"theta": "abc"})
