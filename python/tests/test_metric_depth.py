"""blocksim.Metric on deeply nested text: a blocksim.MetricError, never a dead interpreter.

The parser recursed once per unary minus (and per parenthesis); 100000 of them overflowed the
stack and killed the Python process. Each case runs in a child interpreter, so that a crash is
reported as this test's failure (with the child's exit status) instead of taking pytest down.
"""

import os
import subprocess
import sys
import textwrap

import pytest

CHILD = textwrap.dedent(
    """
    import sys
    import blocksim
    text = sys.stdin.read()
    try:
        blocksim.Metric(text)
    except blocksim.MetricError as e:
        print("MetricError:", str(e)[-120:])
        sys.exit(0)
    print("parsed without an error")
    sys.exit(3)
    """
)


def run_child(text):
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
    return subprocess.run(
        [sys.executable, "-c", CHILD], input=text, env=env, capture_output=True, text=True, timeout=120
    )


@pytest.mark.parametrize(
    "name, text",
    [
        ("100000 unary minus", "-" * 100000 + "x"),
        ("50000 parentheses", "(" * 50000 + "x" + ")" * 50000),
        ("a sum of 100000 terms", "+".join(["x"] * 100000)),
        ("100000 nested calls", "abs(" * 100000 + "x" + ")" * 100000),
    ],
    ids=["unary_minus", "parentheses", "sum", "calls"],
)
def test_deep_metric_raises_metric_error(name, text):
    r = run_child(text)
    assert r.returncode == 0, f"{name}: child exited {r.returncode}; stdout {r.stdout!r} stderr {r.stderr[-500:]!r}"
    assert "nests deeper than 256 levels" in r.stdout, r.stdout


def test_nesting_within_the_limit_still_parses():
    import blocksim

    m = blocksim.Metric("final(" + "-" * 200 + "x)")  # 202 levels: below the limit of 256
    assert m.columns == ["x"]
