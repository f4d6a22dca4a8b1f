#!/usr/bin/env bash
# Agreement with peers: rpr's URDF export loaded in Pinocchio and its MJCF export loaded
# in MuJoCo must give rpr's forward kinematics, mass matrix M (CRBA), gravity G and RNEA
# torques on random states of the report's arm and of random robots, to 1e-9.
#
#   scripts/check-peers.sh [--random N] [--states N] [--seed S] [--tol T] [--keep DIR]
#
# Creates (once) a Python virtual environment in ${RPR_PEERS_CACHE:-~/.cache/rpr-peers-py}
# with Pinocchio (PyPI: pin) and MuJoCo from PyPI, then runs
# `cargo run -p rpr-tests --example peers_dump` and scripts/peers/compare.py.
# PIN_VERSION / MUJOCO_VERSION override the pinned versions.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cache="${RPR_PEERS_CACHE:-$HOME/.cache/rpr-peers-py}"
venv="$cache/venv"
pin_version="${PIN_VERSION:-4.1.0}"
mujoco_version="${MUJOCO_VERSION:-4.0.1}"

random=10 states=100 seed=452 tol=1e-9 keep=""
while [ $# -gt 0 ]; do
    case "$1" in
        --random) random="$2"; shift 2 ;;
        --states) states="$2"; shift 2 ;;
        --seed) seed="$2"; shift 2 ;;
        --tol) tol="$2"; shift 2 ;;
        --keep) keep="$2"; shift 2 ;;
        -h|--help) sed -n '2,12p' "$0"; exit 0 ;;
        *) echo "check-peers.sh: unknown argument $1" >&2; exit 2 ;;
    esac
done

if ! "$venv/bin/python" -c "import pinocchio, mujoco" 2>/dev/null; then
    echo "== creating $venv with pin==$pin_version and mujoco==$mujoco_version"
    mkdir -p "$cache"
    python3 -m venv "$venv"
    "$venv/bin/python" -m pip install --quiet --upgrade pip
    "$venv/bin/python" -m pip install --quiet "pin==$pin_version" "mujoco==$mujoco_version"
fi

if [ -n "$keep" ]; then
    out="$keep"
    mkdir -p "$out"
else
    out="$(mktemp -d)"
    trap 'rm -rf "$out"' EXIT
fi

echo "== exporting robots to $out"
(cd "$root" && cargo run --quiet -p rpr-tests --example peers_dump -- \
    --out "$out" --random "$random" --states "$states" --seed "$seed")

echo "== comparing with Pinocchio and MuJoCo"
"$venv/bin/python" "$root/scripts/peers/compare.py" "$out" --tol "$tol" --json "$out/results.json"
