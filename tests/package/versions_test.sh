#!/usr/bin/env bash
# versions_test.sh SOURCE_DIR BUILD_DIR PIP_WORK DEB_WORK HAVE_PIP
# One version, the CMake project version read here from CMakeLists.txt: `blocksim --version`,
# the run record's blocksim_version, the Python module's __version__ (build tree and the pip
# install of pip_test.sh), the installed distribution's metadata, the wheel's file name and the
# .deb's file name and Version field (deb_test.sh).
set -euo pipefail
SRC=$1 BUILD=$2 PIP=$3 DEB=$4 HAVE_PIP=$5
fail() { echo "versions_test: $*" >&2; exit 1; }
V=$(sed -n 's/^project(blocksim VERSION \([0-9][0-9.]*\)[ )].*/\1/p' "$SRC/CMakeLists.txt")
[[ "$V" =~ ^[0-9]+\.[0-9]+\.[0-9]+$ ]] || fail "no project(blocksim VERSION x.y.z) in CMakeLists.txt: '$V'"
echo "CMake project version: $V"

got=$("$BUILD/blocksim" --version)
[ "$got" = "blocksim $V" ] || fail "blocksim --version printed '$got'"

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$BUILD/blocksim" run "$SRC/diagrams/demo/van_der_pol.xml" --t-end 0.1 --out "$work" --quiet
grep -q "\"blocksim_version\": \"$V\"" "$work/van_der_pol.json" ||
  fail "run record: $(grep blocksim_version "$work/van_der_pol.json")"

if [ "$HAVE_PIP" = 1 ]; then
  got=$(PYTHONPATH="$BUILD/python" /usr/bin/python3 -c "import blocksim; print(blocksim.__version__)")
  [ "$got" = "$V" ] || fail "blocksim.__version__ (build tree) is '$got'"
  got=$("$PIP/venv/bin/python" -c "import blocksim, importlib.metadata as m; print(blocksim.__version__, m.version('blocksim'))")
  [ "$got" = "$V $V" ] || fail "pip-installed blocksim.__version__ and metadata: '$got'"
  ls "$PIP/wheel/blocksim-$V-"*.whl >/dev/null 2>&1 || fail "no wheel blocksim-$V-*.whl in $PIP/wheel: $(ls "$PIP/wheel")"
fi

deb="$DEB/blocksim_${V}_$(dpkg --print-architecture).deb"
[ -f "$deb" ] || fail "no $deb: $(ls "$DEB")"
[ "$(dpkg-deb -f "$deb" Version)" = "$V" ] || fail "the .deb's Version is $(dpkg-deb -f "$deb" Version)"
echo "blocksim --version, the run record, __version__, the wheel and the .deb agree: $V"
