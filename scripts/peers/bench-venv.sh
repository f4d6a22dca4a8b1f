# Sourced by scripts/peers/pinocchio-urdf-bench.sh and scripts/peers/import-bench-robots.sh:
# a cache venv with Pinocchio 4.1 (C++ headers and the compiled URDF parser), Eigen, the
# urdfdom headers and example-robot-data (the URDFs of the benchmarked arms), all from PyPI.
# Sets BENCH_VENV, BENCH_PREFIX (the wheels' cmeel.prefix), ERD_ROBOTS (the URDFs) and
# BENCH_ARMS (name|URDF under ERD_ROBOTS|tip link: the arms of configs/NAME.toml).
#
# Environment: RPR_BENCH_PY (default ~/.cache/rpr-bench-py); the versions below can be
# overridden with PIN_VERSION, EIGEN_VERSION, URDFDOM_HEADERS_VERSION, ERD_VERSION.
BENCH_CACHE="${RPR_BENCH_PY:-${XDG_CACHE_HOME:-$HOME/.cache}/rpr-bench-py}"
BENCH_VENV="$BENCH_CACHE/venv"
PIN_VERSION="${PIN_VERSION:-4.1.0}"
EIGEN_VERSION="${EIGEN_VERSION:-3.4.1}"
URDFDOM_HEADERS_VERSION="${URDFDOM_HEADERS_VERSION:-3.0.0}"
ERD_VERSION="${ERD_VERSION:-6.0.0}"
bench_venv_ok() {
  "$BENCH_VENV/bin/python" - "$PIN_VERSION" "$ERD_VERSION" 2>/dev/null <<'PY'
import sys
from importlib.metadata import version
ok = version("pin") == sys.argv[1] and version("example-robot-data") == sys.argv[2]
ok = ok and all(version(p) for p in ("cmeel-eigen", "cmeel-urdfdom-headers"))
sys.exit(0 if ok else 1)
PY
}
if ! bench_venv_ok; then
  echo "bench-venv: installing pin==$PIN_VERSION cmeel-eigen==$EIGEN_VERSION cmeel-urdfdom-headers==$URDFDOM_HEADERS_VERSION example-robot-data==$ERD_VERSION into $BENCH_VENV (first run: a few minutes)" >&2
  mkdir -p "$BENCH_CACHE"
  [ -x "$BENCH_VENV/bin/python" ] || python3 -m venv "$BENCH_VENV"
  "$BENCH_VENV/bin/python" -m pip install --quiet "pin==$PIN_VERSION" "cmeel-eigen==$EIGEN_VERSION" \
    "cmeel-urdfdom-headers==$URDFDOM_HEADERS_VERSION" "example-robot-data==$ERD_VERSION" >&2
fi
BENCH_PREFIX="$("$BENCH_VENV/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')/cmeel.prefix"
ERD_ROBOTS="$BENCH_PREFIX/share/example-robot-data/robots"
for need in include/pinocchio include/eigen3 include/urdfdom_headers lib/libpinocchio_parsers.so share/example-robot-data/robots; do
  [ -e "$BENCH_PREFIX/$need" ] || { echo "bench-venv: $BENCH_PREFIX/$need not found" >&2; exit 1; }
done
BENCH_ARMS=(
  "ur5|ur_description/urdf/ur5_robot.urdf|tool0"
  "panda|panda_description/urdf/panda.urdf|panda_link8"
)
