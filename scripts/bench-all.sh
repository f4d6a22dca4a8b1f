#!/usr/bin/env bash
# Runs every benchmark of rpr in one sitting beside the Pinocchio peer benches (the report
# arm's, ../shared/peers/pinocchio-bench.sh, and the URDF arms', scripts/peers/pinocchio-urdf-bench.sh
# for configs/ur5.toml and configs/panda.toml), then prints one table of medians with the
# rpr / Pinocchio ratios, the targets, the CPU model and the date.
#
#   scripts/bench-all.sh [--no-peers] [--out FILE] [--warm-up S] [--time S] [-- FILTER...]
#
#   --no-peers    skip the Pinocchio benches (both)
#   --out FILE    also write the table (markdown) to FILE
#   --warm-up S   criterion warm-up per bench, s (default 1)
#   --time S      criterion measurement per bench, s (default 3)
#   FILTER...     criterion filters (regexes on bench ids), e.g. -- batch/ scaling/ (criterion
#                 takes one: they are joined with '|')
#
# Environment: CARGO_TARGET_DIR (default ./target), RPR_PEERS (the peers folder; default
# ../shared/peers beside the repository), PEER_REPEATS (default 11), RPR_BENCH_PY (the URDF
# peer bench's venv and build, default ~/.cache/rpr-bench-py; see scripts/peers/bench-venv.sh).
# Takes about 6-11 minutes on 2 cores (the release build of the workspace 2-6 min, ~35
# criterion benches ~5 min, the peers a few seconds once compiled).
# Ratios, not absolute times, are what carries over between machines: run it on an idle
# machine.
set -euo pipefail

ROOT="$(cd "$(dirname "$0")/.." && pwd)"
cd "$ROOT"
PEERS_DIR="${RPR_PEERS:-$ROOT/../shared/peers}"
WARM=1
MEAS=3
OUT=""
RUN_PEERS=1
FILTERS=()
while [ $# -gt 0 ]; do
  case "$1" in
    --no-peers) RUN_PEERS=0 ;;
    --out) OUT="$2"; shift ;;
    --warm-up) WARM="$2"; shift ;;
    --time) MEAS="$2"; shift ;;
    --) shift; [ $# -gt 0 ] && FILTERS=("$(IFS='|'; echo "$*")"); break ;;
    -h|--help) sed -n '2,23p' "$0"; exit 0 ;;
    *) echo "bench-all.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done
command -v python3 >/dev/null || { echo "bench-all.sh: python3 is needed to read criterion's results" >&2; exit 1; }

WORK="$(mktemp -d "${TMPDIR:-/tmp}/rpr-bench.XXXXXX")"
trap 'rm -rf "$WORK"' EXIT
# Fresh criterion results for this sitting only (no stale ids from earlier runs).
export CRITERION_HOME="$WORK/criterion"
START=$(date +%s)
log() { printf '[bench-all %4ss] %s\n' "$(( $(date +%s) - START ))" "$*" >&2; }

log "building the benches (cargo bench --workspace --no-run)"
if ! cargo bench --workspace --no-run --quiet >"$WORK/build.txt" 2>&1; then
  log "the workspace's benches do not all build; going on bench by bench. The build said:"
  grep -E '^(error|warning: unused)' -A6 "$WORK/build.txt" | head -40 >&2 || true
fi

PEER_JSON="$WORK/pinocchio.json"
if [ "$RUN_PEERS" = 1 ]; then
  if [ -f "$PEERS_DIR/pinocchio-bench.sh" ]; then
    log "Pinocchio peer bench ($PEERS_DIR/pinocchio-bench.sh ${PEER_REPEATS:-11})"
    if ! bash "$PEERS_DIR/pinocchio-bench.sh" "${PEER_REPEATS:-11}" "$PEER_JSON" >"$WORK/pinocchio.txt" 2>&1; then
      log "the peer bench failed; its output:"; cat "$WORK/pinocchio.txt" >&2; rm -f "$PEER_JSON"
    fi
  else
    log "no peer bench at $PEERS_DIR (set RPR_PEERS); the table will have no Pinocchio column"
  fi
fi

URDF_DIR="$WORK/urdf-peers"
mkdir -p "$URDF_DIR"
if [ "$RUN_PEERS" = 1 ]; then
  # The arms from URDFs: checks first that rpr and Pinocchio's reduced model agree (tau, M, FD,
  # tip pose to 1e-9), then times; a failed check leaves the robots/* rows without a peer.
  log "building rpr for the URDF peer bench's check (cargo build --release -p rpr-cli)"
  if cargo build --quiet --release -p rpr-cli >"$WORK/rpr-build.txt" 2>&1; then
    log "URDF peer bench (scripts/peers/pinocchio-urdf-bench.sh --repeats ${PEER_REPEATS:-11})"
    if ! bash "$ROOT/scripts/peers/pinocchio-urdf-bench.sh" --repeats "${PEER_REPEATS:-11}" --json-dir "$URDF_DIR" \
        --rpr "${CARGO_TARGET_DIR:-$ROOT/target}/release/rpr" >"$WORK/pinocchio-urdf.txt" 2>&1; then
      log "the URDF peer bench failed; its output:"; cat "$WORK/pinocchio-urdf.txt" >&2; rm -f "$URDF_DIR"/*.json
    else
      grep '^check ' "$WORK/pinocchio-urdf.txt" >&2 || true
    fi
  else
    log "rpr does not build; no URDF peer bench. The build said:"; tail -20 "$WORK/rpr-build.txt" >&2
  fi
fi

LOAD0="$(cut -d' ' -f1-3 /proc/loadavg)"
log "criterion benches (--warm-up-time $WARM --measurement-time $MEAS); load average $LOAD0"
# One bench binary failing must not lose the others' numbers: run each target on its own.
FAILED=()
for target in $(cargo metadata --format-version 1 --no-deps | python3 -c '
import json, sys
m = json.load(sys.stdin)
for p in m["packages"]:
    for t in p["targets"]:
        if "bench" in t["kind"]:
            print(p["name"] + ":" + t["name"])
'); do
  pkg="${target%%:*}"; bench="${target#*:}"
  log "  $pkg --bench $bench"
  # --workspace keeps the feature resolution of the build above (no rebuild per package).
  if ! cargo bench --quiet --workspace --bench "$bench" -- --warm-up-time "$WARM" --measurement-time "$MEAS" \
      ${FILTERS[@]+"${FILTERS[@]}"} >"$WORK/$pkg-$bench.txt" 2>&1; then
    FAILED+=("$pkg/$bench"); log "  $pkg --bench $bench FAILED:"; tail -20 "$WORK/$pkg-$bench.txt" >&2
  fi
done

log "done in $(( $(date +%s) - START )) s; table:"
CPU="$(lscpu | sed -n 's/^Model name:[[:space:]]*//p' | head -1)"
python3 - "$CRITERION_HOME" "$PEER_JSON" "$CPU" "$(date -u '+%Y-%m-%d %H:%M UTC')" \
  "$(rustc --version)" "$(git rev-parse --short HEAD 2>/dev/null || echo '?')" "$(nproc)" "${OUT:-}" \
  "$LOAD0" "$(cut -d' ' -f1-3 /proc/loadavg)" "$URDF_DIR" "${WORK}/pinocchio-urdf.txt" <<'PY'
import glob, json, os, sys

crit, peer_json, cpu, date, rustc, rev, ncpu, out, load0, load1, urdf_dir, urdf_txt = sys.argv[1:13]

# rpr bench id -> the Pinocchio / C++ row it answers (prefix match on the peer's label).
PEERS = {
    "torque/rnea": "pinocchio rnea",
    "torque/nonlinear_effects": "pinocchio nonLinearEffects",
    "mass_matrix/crba": "pinocchio crba",
    "gravity/rnea": "pinocchio computeGeneralizedGravity",
    "forward/fd": "pinocchio aba",
    "forward/aba": "pinocchio aba",
    "kinematics/fk": "pinocchio forwardKinematics",
    "kinematics/fk_into_buffer": "pinocchio forwardKinematics",
    "torque/closed_form": "closed-form tau, scalar",
    "batch/closed_form_scalar": "closed-form tau, scalar",
    "batch/closed_form": "closed-form tau, SIMD batch SoA, 100k pool",
    "batch/closed_form_parallel": "closed-form tau, SIMD batch SoA, 100k pool",
    "batch/rnea": "pinocchio rnea",
    "batch/rnea_loop": "pinocchio rnea",
    "batch/rnea_parallel": "pinocchio rnea",
    "scaling/rnea/3": "pinocchio rnea",
    "scaling/crba/3": "pinocchio crba",
}

# robots/<arm>/<bench> -> the row of the URDF peer bench of that arm.
ROBOT_PEERS = {
    "rnea": "pinocchio rnea",
    "crba": "pinocchio crba",
    "forward": "pinocchio aba",
    "fk": "pinocchio forwardKinematics (pos only)",
}

peers = {}
if peer_json and os.path.exists(peer_json):
    peers = {k: v["median_ns"] for k, v in json.load(open(peer_json))["results"].items()}
# arm -> {label: median}
urdf_peers = {}
for f in sorted(glob.glob(os.path.join(urdf_dir, "*.json"))):
    d = json.load(open(f))
    urdf_peers[d["robot"]] = {k: v["median_ns"] for k, v in d["results"].items()}

def peer(label, table=None):
    for k, v in (peers if table is None else table).items():
        if k.startswith(label):
            return k, v
    return None, None

def peer_of(bid):
    """(peer label as shown, median) of an rpr bench id, or (None, None)."""
    parts = bid.split("/")
    if len(parts) == 3 and parts[0] == "robots" and parts[2] in ROBOT_PEERS:
        k, v = peer(ROBOT_PEERS[parts[2]], urdf_peers.get(parts[1], {}))
        return (f"{k} ({parts[1]}, URDF)" if k else None), v
    label = PEERS.get(bid)
    return peer(label) if label else (None, None)

rows = []
for dirpath, dirs, files in os.walk(crit):
    if os.path.basename(dirpath) == "new" and "estimates.json" in files and "benchmark.json" in files:
        b = json.load(open(os.path.join(dirpath, "benchmark.json")))
        e = json.load(open(os.path.join(dirpath, "estimates.json")))
        med = e["median"]["point_estimate"]  # ns per iteration
        elements = (b.get("throughput") or {}).get("Elements")
        rows.append((b["full_id"], med, elements))

def fmt_ns(x):
    if x >= 1e6: return f"{x / 1e6:.3g} ms"
    if x >= 1e3: return f"{x / 1e3:.3g} µs"
    return f"{x:.3g} ns"

def key(r):
    parts = r[0].split("/")
    return [(0, int(p)) if p.isdigit() else (1, p) for p in parts]

lines = []
lines.append(f"rpr benchmarks, {date}; CPU: {cpu} ({ncpu} cores); {rustc}; rpr {rev}; load average (1, 5, 15 min) {load0} at the start of the criterion runs, {load1} at the end")
lines.append("medians of criterion (rpr) and of the C++ peer bench (Pinocchio 4.1, -O3 -march=native) in one sitting;")
lines.append("ratio = rpr / peer (below 1: rpr faster). Per-state times for batch benches (Throughput::Elements).")
lines.append("")
lines.append("| bench | rpr median | per state | peer | peer median | ratio |")
lines.append("|---|---:|---:|---|---:|---:|")
for bid, med, elements in sorted(rows, key=key):
    per = med / elements if elements else med
    pk, pv = peer_of(bid)
    ratio = f"{per / pv:.2f}" if pv else ""
    lines.append(f"| {bid} | {fmt_ns(med)} | {fmt_ns(per) if elements else ''} | {pk or ''} | "
                 f"{fmt_ns(pv) if pv else ''} | {ratio} |")
if peers:
    lines.append("")
    lines.append("Peer bench, all rows (ns per call or per state):")
    for k, v in peers.items():
        lines.append(f"  {k:<52} {v:9.1f}")
for arm, rows_ in urdf_peers.items():
    lines.append("")
    lines.append(f"URDF peer bench, {arm} (Pinocchio's model reduced to configs/{arm}.toml's chain; ns per call):")
    for k, v in rows_.items():
        lines.append(f"  {k:<52} {v:9.1f}")
if os.path.exists(urdf_txt):
    checks = [l.rstrip() for l in open(urdf_txt) if l.startswith("check ")]
    if checks:
        lines.append("")
        lines.append("Agreement checked before timing (scripts/peers/urdf_check.py):")
        lines.extend("  " + c for c in checks)
# Targets (issue 14): each arm against its URDF peer; the report arm's four must not regress
# from the record sitting (BENCHMARKS.md, 2026-12-13 10:06 UTC).
by_med = {bid: med for bid, med, _ in rows}
TARGETS = [(f"robots/{arm}/{b}", t, "target") for arm in sorted({r[0].split("/")[1] for r in rows
            if r[0].startswith("robots/")}) for b, t in (("rnea", 1 / 3), ("crba", 1 / 2), ("forward", 1 / 2), ("fk", 1 / 2))]
TARGETS += [("torque/rnea", 0.24, "record"), ("mass_matrix/crba", 0.39, "record"),
            ("forward/fd", 0.23, "record"), ("kinematics/fk", 0.33, "record")]
target_rows = []
for bid, t, kind in TARGETS:
    pk, pv = peer_of(bid)
    if bid in by_med and pv:
        r = by_med[bid] / pv
        verdict = ("met" if r <= t else "**missed**") if kind == "target" else \
            ("no regression" if r <= t * 1.1 else "**regressed** (>10%)")
        want = f"<= {'1/3' if abs(t - 1 / 3) < 1e-9 else '1/2' if t == 0.5 else t}" if kind == "target" else f"record {t:.2f}"
        target_rows.append(f"| `{bid}` | {fmt_ns(by_med[bid])} | {pk} {fmt_ns(pv)} | {r:.2f} | {want} | {verdict} |")
if target_rows:
    lines.append("")
    lines.append("Against the targets (robots: issue 14; report arm: the record sitting's ratios, within 10%):")
    lines.append("")
    lines.append("| bench | rpr | peer (same sitting) | ratio | target | |")
    lines.append("|---|---:|---|---:|---|---|")
    lines.extend(target_rows)
# Two cores: every `X_parallel` bench beside its serial twin (`X_serial`, else `X`).
by_id = {bid: (med, elements) for bid, med, elements in rows}
pairs = []
for bid, med, _ in sorted(rows, key=key):
    if bid.endswith("_parallel"):
        base = bid[: -len("_parallel")]
        serial = next((c for c in (base + "_serial", base) if c in by_id), None)
        if serial:
            pairs.append((serial, bid, by_id[serial][0], med))
if pairs:
    lines.append("")
    lines.append(f"Serial against parallel ({ncpu} cores; speed-up = serial / parallel median):")
    lines.append("")
    lines.append("| serial bench | median | parallel bench | median | speed-up |")
    lines.append("|---|---:|---|---:|---:|")
    for serial, par, ms, mp in pairs:
        lines.append(f"| {serial} | {fmt_ns(ms)} | {par} | {fmt_ns(mp)} | {ms / mp:.2f}x |")
text = "\n".join(lines)
print(text)
if out:
    with open(out, "w") as f:
        f.write(text + "\n")
PY
if [ ${#FAILED[@]} -gt 0 ]; then
  echo "bench-all.sh: these benches failed: ${FAILED[*]}" >&2
  exit 1
fi
