"""The output cap in Python: a run (or a sweep point) whose log, written as CSV, may exceed
max_output bytes (default 2 GiB) is refused before it starts, as `blocksim run --max-output`."""
import pytest

import blocksim


def test_run_above_the_default_cap_is_refused_before_it_starts(vdp):
    m = blocksim.load(vdp)
    # 2e8 rows of t, x, v: up to 1.5e10 bytes of CSV, above the default 2 GiB.
    with pytest.raises(blocksim.DiagramError, match=r"more than the output cap of 2147483648 bytes"):
        m.run(t_end=2e5, output_step=1e-3)


def test_max_output_lowers_and_zero_lifts_the_cap(vdp):
    m = blocksim.load(vdp)
    with pytest.raises(blocksim.DiagramError, match=r"\(21 rows x 3 columns x 25 bytes\), more than "
                                                     r"the output cap of 1000 bytes"):
        m.run(t_end=2, output_step=0.1, max_output=1000)
    assert m.run(t_end=2, output_step=0.1, max_output=0).completed
    assert m.run(t_end=2, output_step=0.1).completed


def test_sweep_point_above_the_cap_is_an_error_row(vdp):
    t = blocksim.sweep(vdp, {"mu": [1, 2]}, t_end=2, output_step=0.1, max_output=1000,
                       as_frame=False)
    assert list(t["status"]) == ["error", "error"]
    assert "more than the output cap of 1000 bytes" in t["message"][0]
    t = blocksim.sweep(vdp, {"mu": [1, 2]}, t_end=2, output_step=0.1, as_frame=False)
    assert list(t["status"]) == ["completed", "completed"]
