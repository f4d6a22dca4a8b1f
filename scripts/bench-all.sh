#!/usr/bin/env bash
# Runs every benchmark of rpr in one sitting beside the Pinocchio peer bench, then prints
# one table of medians with the rpr / Pinocchio ratios, the CPU model and the date.
#
#   scripts/bench-all.sh [--no-peers] [--out FILE] [--warm-up S] [--time S] [-- FILTER...]
#
#   --no-peers    skip the Pinocchio bench (../shared/peers/pinocchio-bench.sh)
#   --out FILE    also write the table (markdown) to FILE
#   --warm-up S   criterion warm-up per bench, s (default 1)
#   --time S      criterion measurement per bench, s (default 3)
#   FILTER...     criterion filters (regexes on bench ids), e.g. -- batch/ scaling/
#
# Environment: CARGO_TARGET_DIR (default ./target), RPR_PEERS (the peers folder; default
# ../shared/peers beside the repository), PEER_REPEATS (default 11).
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
    --) shift; FILTERS=("$@"); break ;;
    -h|--help) sed -n '2,19p' "$0"; exit 0 ;;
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
  "$LOAD0" "$(cut -d' ' -f1-3 /proc/loadavg)" <<'PY'
import json, os, sys

crit, peer_json, cpu, date, rustc, rev, ncpu, out, load0, load1 = sys.argv[1:11]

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

peers = {}
if peer_json and os.path.exists(peer_json):
    peers = {k: v["median_ns"] for k, v in json.load(open(peer_json))["results"].items()}

def peer(label):
    for k, v in peers.items():
        if k.startswith(label):
            return k, v
    return None, None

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
    label = PEERS.get(bid)
    pk, pv = peer(label) if label else (None, None)
    ratio = f"{per / pv:.2f}" if pv else ""
    lines.append(f"| {bid} | {fmt_ns(med)} | {fmt_ns(per) if elements else ''} | {pk or ''} | "
                 f"{fmt_ns(pv) if pv else ''} | {ratio} |")
if peers:
    lines.append("")
    lines.append("Peer bench, all rows (ns per call or per state):")
    for k, v in peers.items():
        lines.append(f"  {k:<52} {v:9.1f}")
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
