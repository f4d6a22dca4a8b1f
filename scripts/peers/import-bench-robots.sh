#!/usr/bin/env bash
# Writes configs/ur5.toml and configs/panda.toml, the benchmarked arms, with `rpr import urdf`
# from the URDFs of PyPI's example-robot-data (installed by bench-venv.sh), each to its
# flange link, with a header naming the source file, the package version and the command.
#
#   scripts/peers/import-bench-robots.sh [--rpr BIN] [--rev TEXT] [--out-dir DIR]
#
#   --rpr BIN      the rpr binary (default: cargo build --release -p rpr-cli, then
#                  $CARGO_TARGET_DIR/release/rpr); it needs `rpr import urdf --tip`
#   --rev TEXT     how the header names that binary's source (default: git describe here)
#   --out-dir DIR  default: configs/ of this repository
#
# Tips (the arm's flange, where a tool is bolted on; what hangs beyond it is folded in):
#   ur5    tool0        "Frame coincident with all-zeros TCP on UR controller" (the URDF's
#                       comment): the tool flange; ee_link is the legacy x-forward frame
#   panda  panda_link8  Franka's flange frame (0.107 m along joint 7's axis); the hand
#                       (panda_hand, its TCP and fingers) is a tool on it: its mass is
#                       folded into link 7 with the fingers locked at 0, as Pinocchio's
#                       buildReducedModel does
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
RPR="" REV="" OUT_DIR="$ROOT/configs"
while [ $# -gt 0 ]; do
  case "$1" in
    --rpr) RPR="$2"; shift ;;
    --rev) REV="$2"; shift ;;
    --out-dir) OUT_DIR="$2"; shift ;;
    -h|--help) sed -n '2,20p' "$0"; exit 0 ;;
    *) echo "import-bench-robots.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
  shift
done
. "$ROOT/scripts/peers/bench-venv.sh"
if [ -z "$RPR" ]; then
  (cd "$ROOT" && cargo build --quiet --release -p rpr-cli)
  RPR="${CARGO_TARGET_DIR:-$ROOT/target}/release/rpr"
fi
[ -n "$REV" ] || REV="$(git -C "$ROOT" describe --always --dirty 2>/dev/null || echo '?')"
"$RPR" import --help | grep -q -- '--tip' || { echo "import-bench-robots.sh: $RPR has no 'import urdf --tip'" >&2; exit 1; }

# Why each tip (bench-venv.sh's BENCH_ARMS names the arms, their URDFs and tips).
declare -A TITLE=([ur5]="UR5" [panda]="Franka Emika Panda")
declare -A WHY=(
  [ur5]="the tool flange (the URDF: 'Frame coincident with all-zeros TCP on UR controller'); ee_link is the legacy x-forward frame"
  [panda]="the flange, 0.107 m along joint 7's axis; the hand (panda_hand, fingers locked at 0) is a tool on it, its mass folded into link 7 as Pinocchio's buildReducedModel does"
)
for arm in "${BENCH_ARMS[@]}"; do
  IFS='|' read -r name rel tip <<<"$arm"
  title="${TITLE[$name]}" why="${WHY[$name]}"
  urdf="$ERD_ROBOTS/$rel"
  tmp="$(mktemp)"
  "$RPR" import urdf "$urdf" --tip "$tip" --out "$tmp" 2>"$tmp.log" || { cat "$tmp.log" >&2; exit 1; }
  {
    echo "# $title, imported from example-robot-data $ERD_VERSION (PyPI), robots/$rel"
    echo "# (sha256 $(sha256sum "$urdf" | cut -c1-16)...)."
    echo "Tip link $tip: $why." | fold -s -w 96 | sed 's/ *$//; s/^/# /'
    echo "#"
    echo "# Written by scripts/peers/import-bench-robots.sh with rpr $REV:"
    echo "#   rpr import urdf \$ERD/robots/$rel --tip $tip --out configs/$name.toml"
    echo "# with ERD = example-robot-data's share/example-robot-data. rpr said:"
    fold -s -w 94 "$tmp.log" | sed 's/ *$//; s/^/#   /'
    echo "# Regenerate rather than edit: the benches (robots/$name/*) and the Pinocchio peer bench"
    echo "# (scripts/peers/pinocchio-urdf-bench.sh) read this file and the URDF respectively."
    echo
    cat "$tmp"
  } >"$OUT_DIR/$name.toml"
  rm -f "$tmp" "$tmp.log"
  echo "wrote $OUT_DIR/$name.toml" >&2
done
