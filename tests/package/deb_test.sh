#!/usr/bin/env bash
# deb_test.sh SOURCE_DIR BUILD_DIR WORK_DIR HAVE_PYTHON HAVE_MAN
# `cpack -G DEB` in the build tree, then what a user of the package gets, unpacked with
# `dpkg -x` into a temporary root (as `dpkg -i` would put it under /): from an unrelated
# directory the packaged command runs cobot/exp_7_3_line.xml found on its installed diagram
# path, the packaged Python module does the same, and examples/consumer builds against the
# packaged headers and CMake package. Nothing but the root's own files is used: no
# BLOCKSIM_PATH, no LD_LIBRARY_PATH (the command and the module find libblocksim.so and the
# diagrams relative to themselves).
set -euo pipefail
SRC=$1 BUILD=$2 WORK=$3 HAVE_PYTHON=$4 HAVE_MAN=$5
rm -rf "$WORK"
mkdir -p "$WORK/elsewhere"
unset BLOCKSIM_PATH PYTHONPATH LD_LIBRARY_PATH || true
fail() { echo "deb_test: $*" >&2; exit 1; }

VERSION=$(sed -n 's/^project(blocksim VERSION \([0-9.]*\).*/\1/p' "$SRC/CMakeLists.txt")
ARCH=$(dpkg --print-architecture)
DEB="$WORK/blocksim_${VERSION}_${ARCH}.deb"
start=$(date +%s)
cpack -G DEB --config "$BUILD/CPackConfig.cmake" -B "$WORK" >"$WORK/cpack.log" 2>&1 ||
  { cat "$WORK/cpack.log"; fail "cpack -G DEB failed"; }
echo "cpack -G DEB took $(($(date +%s) - start)) s"
[ -f "$DEB" ] || { ls "$WORK"; fail "no $DEB"; }

# The control fields: the version, the Debian packages of the shared libraries, the interpreter.
dpkg-deb -f "$DEB" Package Version Architecture Depends Recommends | tee "$WORK/control"
[ "$(dpkg-deb -f "$DEB" Version)" = "$VERSION" ] || fail "Version is not $VERSION"
depends=$(dpkg-deb -f "$DEB" Depends)
for p in libsundials libpugixml libmuparser libc6 libstdc++6; do
  [[ "$depends" == *"$p"* ]] || fail "Depends lacks $p (dpkg-shlibdeps): $depends"
done
if [ "$HAVE_PYTHON" = 1 ]; then
  [[ "$depends" == *"python3-numpy"* ]] || fail "Depends lacks python3-numpy: $depends"
fi
recommends=$(dpkg-deb -f "$DEB" Recommends)
for p in ffmpeg libjs-three gnuplot-nox; do
  [[ "$recommends" == *"$p"* ]] || fail "Recommends lacks $p: $recommends"
done

ROOT="$WORK/root"
dpkg -x "$DEB" "$ROOT"
for f in usr/bin/blocksim usr/include/blocksim/blocksim/blocksim.h \
         usr/include/blocksim/engine/model/version.h usr/share/blocksim/diagrams/cobot/exp_7_3_line.xml \
         usr/share/doc/blocksim/CHANGELOG.md; do
  [ -e "$ROOT/$f" ] || fail "the package lacks /$f"
done
[ -n "$(find "$ROOT/usr/lib" -name 'libblocksim.so.*')" ] || fail "the package lacks libblocksim.so"
[ -n "$(find "$ROOT/usr/lib" -path '*/cmake/blocksim/blocksimConfig.cmake')" ] ||
  fail "the package lacks the CMake package (lib/cmake/blocksim)"
if [ "$HAVE_MAN" = 1 ]; then
  ls "$ROOT"/usr/share/man/man1/blocksim.1* >/dev/null 2>&1 || fail "the package lacks the man page"
  [ -e "$ROOT/usr/share/bash-completion/completions/blocksim" ] || fail "the package lacks the bash completion"
fi

# The packaged command, from an unrelated directory, the diagram by its installed path.
cd "$WORK/elsewhere"
[ "$("$ROOT/usr/bin/blocksim" --version)" = "blocksim $VERSION" ] || fail "--version"
"$ROOT/usr/bin/blocksim" run cobot/exp_7_3_line.xml --out D --quiet
[ -f D/exp_7_3_line.csv ] || fail "no D/exp_7_3_line.csv"
# The installed file was run (the record names it), and the numbers are the build tree's.
grep -q "\"diagram\": \"$(realpath "$ROOT")/usr/share/blocksim/diagrams/cobot/exp_7_3_line.xml\"" \
  D/exp_7_3_line.json || { grep '"diagram"' D/exp_7_3_line.json; fail "not the installed diagram"; }
"$BUILD/blocksim" run "$SRC/diagrams/cobot/exp_7_3_line.xml" --out ref --quiet
cmp D/exp_7_3_line.csv ref/exp_7_3_line.csv || fail "the packaged command's CSV differs from the build tree's"
# Its record reruns: the diagram is found on the installed path again.
"$ROOT/usr/bin/blocksim" rerun D/exp_7_3_line.json --out D2 --quiet
cmp D/exp_7_3_line.csv D2/exp_7_3_line.csv || fail "the rerun's CSV differs"

# The packaged Python module (Debian's dist-packages of the root) with Debian's interpreter.
if [ "$HAVE_PYTHON" = 1 ]; then
  PYDIR="$ROOT/usr/lib/python3/dist-packages"
  ls "$PYDIR"/blocksim/_blocksim*.so >/dev/null || fail "no module in /usr/lib/python3/dist-packages"
  PYTHONPATH="$PYDIR" /usr/bin/python3 - "$VERSION" <<'EOF'
import sys
import blocksim
assert blocksim.__version__ == sys.argv[1], blocksim.__version__
r = blocksim.load("cobot/exp_7_3_line.xml").run()
assert r.completed and "/usr/share/blocksim/diagrams/" in r.record["diagram"], r.record["diagram"]
r.to_mat("line.mat")
print("packaged module:", blocksim.__file__, len(r["l"]), "rows; line.mat")
EOF
fi

# examples/consumer against the packaged headers and CMake package.
cmake -S "$SRC/examples/consumer" -B "$WORK/consumer" -DCMAKE_PREFIX_PATH="$ROOT/usr" \
  -DCMAKE_BUILD_TYPE=Release >"$WORK/consumer.log" 2>&1 || { cat "$WORK/consumer.log"; fail "consumer configure"; }
cmake --build "$WORK/consumer" >>"$WORK/consumer.log" 2>&1 || { cat "$WORK/consumer.log"; fail "consumer build"; }
out=$("$WORK/consumer/consumer" "$ROOT/usr/share/blocksim/diagrams/cobot/exp_5_3_line_free_resize.xml")
echo "$out"
# As in consumer_test.cmake: dl = 0.04 (set by the consumer), l1 from 0.2 m to 0.24 m at most.
[[ "$out" =~ completed\ 1,\ 201\ rows,\ l1\ in\ \[0\.2,\ 0\.24 ]] || fail "unexpected consumer output"
grep -q "$ROOT/usr" "$WORK/consumer/CMakeCache.txt" || fail "the consumer did not use the package"
