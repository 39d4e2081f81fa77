#!/usr/bin/env bash
# Throughput of the sweep engine (docs/sweeps.md#speed): builds the release binary and runs
# `optctl sweep --bench` on 20 of the 10,000 Panda runs of fixtures/sweeps/panda-payload-10k.toml
# (and on 200 runs of the two-link sweep): rows/s at --jobs 1 and --jobs 2, their ratio
# (target >= 1.8) and the per-row overhead beyond the simulation (target < 5 %). Prints
# the load average, since on a shared machine the numbers are only as good as the idle
# cores. Rerun on an idle machine with more repetitions: `REPEAT=5 scripts/sweep-bench.sh`.
# `FULL=1` also times the whole 10,000-run Panda sweep at --jobs 2 (target < 12 min).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
target=${CARGO_TARGET_DIR:-$root/target}
repeat=${REPEAT:-2}
nice -n 5 cargo build -q --release -p optctl
optctl=$target/release/optctl
echo "== $(date -u +%FT%TZ) $(nproc) cores, uptime:$(uptime | sed 's/.*load/ load/')"
echo "== Panda, 10 s, adaptive, rtol 1e-6 (20 of 10,000 runs)"
"$optctl" sweep fixtures/sweeps/panda-payload-10k.toml --bench --jobs 2 --shard 0/500 \
  --repeat "$repeat"
echo "== two-link arm, 10 s, 4 laws (50 of 1,000 runs: 200 rows)"
"$optctl" sweep fixtures/sweeps/two-link-lhs.toml --bench --jobs 2 --shard 0/20 \
  --repeat "$repeat"
if [ "${FULL:-0}" = 1 ]; then
  echo "== the whole Panda sweep, 10,000 runs at --jobs 2"
  out=$target/sweep-bench/panda-payload-10k
  rm -rf "$out"
  /usr/bin/time -v "$optctl" sweep fixtures/sweeps/panda-payload-10k.toml --out "$out" \
    --jobs 2 --quiet 2>&1 | grep -E "sweep|failed|Elapsed|Maximum resident"
fi
