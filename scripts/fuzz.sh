#!/usr/bin/env bash
# Runs the cargo-fuzz targets of fuzz/ (nightly toolchain, `cargo install cargo-fuzz`):
#
#   urdf_load         Model::from_urdf_str on arbitrary text, then M, C, Mdot, G, RNEA,
#                     forward dynamics and the regressor at a fixed state (finite or an error)
#   scenario_prepare  Scenario::parse + prepare on arbitrary text, one closed-loop
#                     evaluation and a short clamped simulation
#
# Usage: scripts/fuzz.sh [TARGET...]        (default: both, one after the other)
# Environment: RUNS (executions per target, default 1000000), TIME (seconds per target,
# overrides RUNS when set), MERGE=1 (afterwards add the new inputs that reach new coverage
# to the committed seed corpus fuzz/corpus/TARGET), SKIP_BUILD=1 (use the last build).
#
# New inputs go to fuzz/target/work/TARGET (not committed), crashes to
# fuzz/artifacts/TARGET/. Reproduce a crash with
#   cargo +nightly fuzz run -O TARGET fuzz/artifacts/TARGET/crash-...
set -euo pipefail
cd "$(dirname "$0")/.."

RUNS=${RUNS:-1000000}
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(urdf_load scenario_prepare)

[ "${SKIP_BUILD:-0}" = 1 ] || cargo +nightly fuzz build -O
bin=fuzz/target/x86_64-unknown-linux-gnu/release

for t in "${targets[@]}"; do
    case $t in
        urdf_load) dict=fuzz/dict/urdf.dict ;;
        scenario_prepare) dict=fuzz/dict/scenario.dict ;;
        *) echo "unknown target $t" >&2; exit 2 ;;
    esac
    mkdir -p "fuzz/target/work/$t" "fuzz/artifacts/$t"
    if [ -n "${TIME:-}" ]; then limit=(-max_total_time="$TIME"); else limit=(-runs="$RUNS"); fi
    echo "== $t: ${limit[*]}"
    log=fuzz/target/work/$t.log
    status=0
    "$bin/$t" "fuzz/target/work/$t" "fuzz/corpus/$t" -dict="$dict" "${limit[@]}" \
        -timeout=10 -rss_limit_mb=2048 -max_len=16384 \
        -artifact_prefix="fuzz/artifacts/$t/" -print_final_stats=1 >"$log" 2>&1 || status=$?
    grep -E '^(Done|stat::number_of_executed_units|stat::average_exec_per_sec)|ERROR|panicked|SUMMARY' "$log" || true
    if [ "$status" != 0 ]; then
        echo "$t failed (exit $status), log $log, input in fuzz/artifacts/$t/" >&2
        exit 1
    fi
    if [ "${MERGE:-0}" = 1 ]; then
        "$bin/$t" -merge=1 "fuzz/corpus/$t" "fuzz/target/work/$t" -max_len=16384 2>&1 |
            grep -E '^MERGE-OUTER: [0-9]+ new files' || true
    fi
done
