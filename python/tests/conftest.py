import os
import pathlib

import pytest

SOURCE = pathlib.Path(os.environ.get("BLOCKSIM_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))


@pytest.fixture
def source():
    return SOURCE


@pytest.fixture
def vdp():
    return str(SOURCE / "diagrams" / "demo" / "van_der_pol.xml")


@pytest.fixture
def exe():
    path = os.environ.get("BLOCKSIM_EXE")
    if not path:
        pytest.skip("BLOCKSIM_EXE not set (run through ctest)")
    return path
