"""`pip install .` (pyproject.toml): the wheel of the Python module blocksim, built by CMake.

setuptools only packs the wheel; CMake builds the module's targets (_blocksim, which builds
libblocksim.so and the .mat plugin it needs) and installs them with
`cmake --install BUILD --component blocksim_wheel` (python/CMakeLists.txt): the package
directory blocksim/ with the module, its own libblocksim.so and .mat plugin, and the thesis
diagrams, on the module's default search path (engine::installed_diagrams_dir).

BUILD is build/pip/cmake in the checkout (configured on the first install, built incrementally
after), or an existing configured build tree given by the environment variable
BLOCKSIM_PIP_BUILD_DIR (only the module's targets are built there; its interpreter must have the
same version as the one pip runs). The version is the CMake project version.
"""

import os
import re
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

from setuptools import Distribution, setup
from setuptools.command.build_py import build_py

ROOT = Path(__file__).resolve().parent


def cmake_project_version():
    text = (ROOT / "CMakeLists.txt").read_text(encoding="utf-8")
    m = re.search(r"project\(\s*blocksim\s+VERSION\s+([0-9]+(?:\.[0-9]+)*)", text)
    if not m:
        raise RuntimeError("CMakeLists.txt: no `project(blocksim VERSION x.y.z ...)`")
    return m.group(1)


def build_dir():
    given = os.environ.get("BLOCKSIM_PIP_BUILD_DIR")
    if given:
        return Path(given).resolve(), True
    return ROOT / "build" / "pip" / "cmake", False


def run(cmd):
    print("blocksim setup.py:", " ".join(str(c) for c in cmd), flush=True)
    subprocess.run([str(c) for c in cmd], check=True)


class BinaryDistribution(Distribution):
    """A wheel for this interpreter and platform (it holds compiled modules)."""

    def has_ext_modules(self):
        return True

    def has_pure_modules(self):  # so that `build` runs build_py, which runs CMake
        return True


class BuildWithCMake(build_py):
    def run(self):
        build, existing = build_dir()
        if existing:
            if not (build / "CMakeCache.txt").is_file():
                raise RuntimeError(f"BLOCKSIM_PIP_BUILD_DIR={build}: not a configured CMake build tree")
        else:
            # Configured once with this interpreter; only the module's targets are built.
            run(["cmake", "-S", ROOT, "-B", build, "-DCMAKE_BUILD_TYPE=Release",
                 "-DBLOCKSIM_BUILD_TESTS=OFF", "-DBLOCKSIM_BUILD_BENCH=OFF",
                 f"-DPython3_EXECUTABLE={sys.executable}"])
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL") or str(os.cpu_count() or 1)
        run(["cmake", "--build", build, "--target", "_blocksim", "-j", jobs])
        suffix = sysconfig.get_config_var("EXT_SUFFIX")
        if not list((build / "python" / "blocksim").glob("_blocksim" + suffix)):
            raise RuntimeError(f"{build}: no python/blocksim/_blocksim{suffix}, the module for this "
                               f"interpreter ({sys.executable}); was the tree configured with "
                               "another Python version?")
        out = Path(self.build_lib).resolve()
        shutil.rmtree(out / "blocksim", ignore_errors=True)  # nothing left from an earlier build
        run(["cmake", "--install", build, "--component", "blocksim_wheel", "--prefix", out])
        # A wheel stores no symbolic link: keep one copy of libblocksim.so, under the name the
        # module links (its SONAME, libblocksim.so.MAJOR.MINOR), instead of two.
        for link in (out / "blocksim").rglob("*.so*"):
            if link.is_symlink():
                target = link.resolve()
                link.unlink()
                if target.parent == link.parent.resolve() and target.exists():
                    target.rename(link)


# setuptools' own files (build/lib..., blocksim.egg-info) beside the CMake tree, not in the checkout.
_build, _existing = build_dir()
build_base = _build / "pip-setuptools" if _existing else _build.parent / "setuptools"
build_base.mkdir(parents=True, exist_ok=True)

setup(
    version=cmake_project_version(),
    distclass=BinaryDistribution,
    cmdclass={"build_py": BuildWithCMake},
    options={"build": {"build_base": str(build_base)},
             "egg_info": {"egg_base": str(build_base)}},
)
