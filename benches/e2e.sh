#!/usr/bin/env bash
# End-to-end benchmark of the `gvcover` commands as a user runs them (issue 15): the release
# binary, one thread, on the scale workload written as scenario files (one disk agent per m²,
# r^s 0.5 m, r^u 0.05 m; benches/examples/scale_scenario.rs). For each command it prints the wall
# time (hyperfine: mean ± σ over the runs, or /usr/bin/time for one run) and the peak resident set
# size (`/usr/bin/time -v`, "Maximum resident set size"), and the machine's load.
#
#   bash benches/e2e.sh                 # 10,000 and 100,000 agents
#   SIZES="10000" RUNS=3 bash benches/e2e.sh
#
# Needs hyperfine (`apt-get install -y hyperfine`; without it each command runs once) and GNU time
# (`/usr/bin/time`). Outputs go to /dev/null; the work files to $E2E_DIR (default target/e2e).
# Targets (issue 15), one thread: eval table of 100,000 ≤ 3 s and 1 GiB, --json ≤ 2× that; the
# outputs of `gvcover run` of 10,000 agents for 100 steps add ≤ 15 % to the steps' time.
set -euo pipefail
cd "$(dirname "$0")/.."
SIZES="${SIZES:-10000 100000}"
RUNS="${RUNS:-3}"
DIR="${E2E_DIR:-target/e2e}"
mkdir -p "$DIR"

cargo build --release -q -p gvcover-runner -p gvcover-benches --example scale_scenario
BIN="${CARGO_TARGET_DIR:-target}/release/gvcover"
GEN="${CARGO_TARGET_DIR:-target}/release/examples/scale_scenario"

# Peak RSS in MiB of one run of the command.
peak_mib() {
    /usr/bin/time -v "$@" 2>&1 >/dev/null | awk '/Maximum resident set size/ { printf "%.0f", $6 / 1024 }'
}

# One line: the label, the wall time, the peak RSS.
measure() {
    local label="$1"
    shift
    local wall
    if command -v hyperfine >/dev/null; then
        wall=$(hyperfine -N --style none --runs "$RUNS" --export-json "$DIR/h.json" "$*" >/dev/null 2>&1 &&
            python3 -c 'import json,sys; r=json.load(open(sys.argv[1]))["results"][0]; print(f"{r[\"mean\"]:.3f} s ± {r[\"stddev\"] or 0:.3f}")' "$DIR/h.json")
    else
        wall=$( { /usr/bin/time -f "%e" "$@" >/dev/null 2>/dev/null; } 2>&1 | tail -1)" s (1 run)"
    fi
    printf '%-44s %-22s peak RSS %6s MiB\n' "$label" "$wall" "$(peak_mib "$@")"
}

printf 'load: %s\n' "$(cut -d' ' -f1-3 /proc/loadavg)"
for n in $SIZES; do
    "$GEN" "$n" "$DIR" 2>/dev/null
    f="$DIR/scale-$n.toml"
    measure "eval table, $n disk agents" "$BIN" --threads 1 eval "$f"
    measure "eval --json --geometry none, $n" "$BIN" --threads 1 eval "$f" --json --geometry none
    measure "eval --json (all), $n" "$BIN" --threads 1 eval "$f" --json
done
if [[ " $SIZES " == *" 10000 "* ]]; then
    f="$DIR/scale-10000.toml"
    measure "run, 10000 disk agents, 100 steps" "$BIN" --threads 1 run "$f" --out "$DIR/run-10000" --force --quiet --yes
fi
printf 'load: %s\n' "$(cut -d' ' -f1-3 /proc/loadavg)"
