#!/usr/bin/env bash
# Pinocchio 4.1 (C++, -O3 -march=native, header-only algorithms) on the benchmarked arms,
# loaded from their URDFs in PyPI's example-robot-data and reduced to the chain rpr imports
# (configs/ur5.toml, configs/panda.toml: every joint off the chain locked at 0), and the
# report's arm (rpr: configs/rpr.toml's DH table, by robot_model.py): rnea, crba, aba,
# computeJointTorqueRegressor, forwardKinematics and neighbours over 100,000 random states
# within the joint limits, medians in ns per call. First checks that rpr and that very model compute the same tau, M,
# forward dynamics and tip pose on random states (urdf_check.py, 1e-9 relative; the URDFs' joint
# friction, Pinocchio's model.damping and model.friction, added to Pinocchio's tau and taken off
# aba's torque, since rpr's torque includes it). The timings are Pinocchio's own algorithms, which
# leave that friction out (rpr's rnea adds b qd + fc sign(qd): the Panda's URDF has damping 0.003).
#
#   scripts/peers/pinocchio-urdf-bench.sh [--repeats R] [--json-dir DIR] [--rpr BIN]
#                                         [--no-check] [--check-only] [ARM...]
#
#   ARM          ur5, panda (default: both), rpr
#   --repeats R  timing rounds per algorithm (default 11; the median is reported)
#   --json-dir   write DIR/ARM.json (the medians) for scripts/bench-all.sh
#   --rpr BIN    the rpr binary for the check (default: cargo build --release -p rpr-cli)
#
# Builds (once; again when the source, the flags or the installed Pinocchio change: a sha256
# stamp beside each binary, not mtimes, so a fresh clone reuses the cache) into $RPR_BENCH_PY/build from the venv of
# bench-venv.sh, PyPI packages only: the model converter (pinocchio_urdf_model, linked with the
# wheel's compiled URDF parser, libpinocchio_parsers + urdfdom) and the timed program
# (pinocchio_urdf_bench, header-only, as ../shared/peers/bench_cpp.cpp). See the .cpp for why two.
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
HERE="$ROOT/scripts/peers"
REPEATS=11 JSON_DIR="" RPR="" CHECK=1 TIMING=1 ARMS_WANTED=()
while [ $# -gt 0 ]; do
  case "$1" in
    --repeats) REPEATS="$2"; shift ;;
    --json-dir) JSON_DIR="$2"; shift ;;
    --rpr) RPR="$2"; shift ;;
    --no-check) CHECK=0 ;;
    --check-only) TIMING=0 ;;
    -h|--help) sed -n '2,25p' "$0"; exit 0 ;;
    -*) echo "pinocchio-urdf-bench.sh: unknown argument '$1'" >&2; exit 2 ;;
    *) ARMS_WANTED+=("$1") ;;
  esac
  shift
done
. "$HERE/bench-venv.sh"
BUILD="$BENCH_CACHE/build"
mkdir -p "$BUILD"
P="$BENCH_PREFIX"
DEFS="-DNDEBUG -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12"
INC="-I$P/include -I$P/include/eigen3"
SRC="$HERE/pinocchio_urdf_bench.cpp"
# Rebuilt when the source, the flags or the Pinocchio install change, not on a file's
# mtime (a fresh clone's source is always newer than the cached binaries): each binary has a
# stamp with the sha256 of what built it.
stale() {  # stale BINARY KEY: true when BINARY is missing or was built from another KEY
  [ ! -x "$1" ] || [ "$(cat "$1.key" 2>/dev/null)" != "$2" ]
}
key() { { sha256sum "$SRC"; echo "$*"; ls -l "$P/lib" 2>/dev/null | grep pinocchio; } | sha256sum | cut -d' ' -f1; }
MODEL_FLAGS="-O2 -std=c++17 -DRPR_URDF_MODEL $DEFS $INC -I$P/include/urdfdom_headers"
BENCH_FLAGS="-O3 -march=native -std=c++17 -Wno-stringop-overread -Wno-array-bounds $DEFS $INC"
MODEL_KEY="$(key $MODEL_FLAGS)"; BENCH_KEY="$(key $BENCH_FLAGS)"
if stale "$BUILD/pinocchio_urdf_model" "$MODEL_KEY"; then
  echo "pinocchio-urdf-bench: compiling the URDF model converter (a few minutes)" >&2
  # The wheel's own ABI: no -march (its libraries are built for the x86-64 baseline).
  # shellcheck disable=SC2086
  g++ $MODEL_FLAGS "$SRC" \
      -o "$BUILD/pinocchio_urdf_model" -L"$P/lib" -Wl,-rpath,"$P/lib" -lpinocchio_parsers -lurdfdom_model
  echo "$MODEL_KEY" > "$BUILD/pinocchio_urdf_model.key"
fi
if stale "$BUILD/pinocchio_urdf_bench" "$BENCH_KEY"; then
  echo "pinocchio-urdf-bench: compiling the timed program (a few minutes)" >&2
  # shellcheck disable=SC2086
  g++ $BENCH_FLAGS "$SRC" -o "$BUILD/pinocchio_urdf_bench" -lm
  echo "$BENCH_KEY" > "$BUILD/pinocchio_urdf_bench.key"
fi
if [ "$CHECK" = 1 ] && [ -z "$RPR" ]; then
  (cd "$ROOT" && cargo build --quiet --release -p rpr-cli)
  RPR="${CARGO_TARGET_DIR:-$ROOT/target}/release/rpr"
fi
WORK="$(mktemp -d "${TMPDIR:-/tmp}/rpr-urdf-bench.XXXXXX")"
trap 'rm -rf "$WORK"' EXIT
[ ${#ARMS_WANTED[@]} -gt 0 ] || ARMS_WANTED=(ur5 panda)
for want in "${ARMS_WANTED[@]}"; do
  found=""
  for arm in "${BENCH_ARMS[@]}" "rpr||"; do
    IFS='|' read -r name rel tip <<<"$arm"
    [ "$name" = "$want" ] && found=1 && break
  done
  [ -n "$found" ] || { echo "pinocchio-urdf-bench.sh: unknown arm '$want'" >&2; exit 2; }
  robot="$ROOT/configs/$name.toml"
  gravity="$(python3 -c 'import sys, tomllib; print(",".join(repr(float(x)) for x in tomllib.load(open(sys.argv[1], "rb"))["gravity"]))' "$robot")"
  if [ "$name" = rpr ]; then
    # The report's arm has no URDF: its DH table written as the model text directly.
    "$BENCH_VENV/bin/python" "$HERE/robot_model.py" "$robot" "$WORK/$name.model"
  else
    "$BUILD/pinocchio_urdf_model" "$ERD_ROBOTS/$rel" "$tip" "$WORK/$name.model"
  fi
  if [ "$CHECK" = 1 ]; then
    "$BUILD/pinocchio_urdf_bench" "$WORK/$name.model" --label "$name" --gravity "$gravity" \
        --check-out "$WORK/$name-check.json" 8 >/dev/null
    python3 "$HERE/urdf_check.py" "$RPR" "$robot" "$WORK/$name-check.json"
  fi
  if [ "$TIMING" = 1 ]; then
    "$BUILD/pinocchio_urdf_bench" "$WORK/$name.model" --label "$name" --gravity "$gravity" --repeats "$REPEATS" \
        ${JSON_DIR:+--json "$JSON_DIR/$name.json"}
  fi
done
