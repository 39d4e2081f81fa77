#!/usr/bin/env bash
# The Ray path of docs/sweeps.md: installs `ray` from PyPI into the venv of
# scripts/python-check.sh (made here when absent), runs examples/python/ray_sweep.py on a
# local Ray cluster with 2 CPUs over the shards of fixtures/sweeps/two-link-small.toml
# (24 runs x 2 laws), and checks that the merged folder holds the files of the unsharded
# `optctl sweep`: runs.csv, traces.csv and summary.json byte for byte, the same kept runs.
# Prints the install and the run times.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
target=${CARGO_TARGET_DIR:-$root/target}
venv=$target/python-check/venv
work=$target/ray-check
py=$venv/bin/python
if [ ! -x "$py" ]; then
  python3 -m venv "$venv"
fi
t0=$SECONDS
"$py" -m pip install -q --disable-pip-version-check ray
echo "ray-check: pip install ray: $((SECONDS - t0)) s ($("$py" -c 'import ray; print(ray.__version__)'))"
cargo build -q -p optctl
optctl=$target/debug/optctl
sweep=fixtures/sweeps/two-link-small.toml
rm -rf "$work"
mkdir -p "$work"
t0=$SECONDS
"$optctl" sweep "$sweep" --out "$work/unsharded" --jobs 2 --quiet > /dev/null
echo "ray-check: unsharded sweep: $((SECONDS - t0)) s"
t0=$SECONDS
"$py" examples/python/ray_sweep.py "$sweep" --out "$work/merged" --shards 3 --num-cpus 2 \
  --optctl "$optctl"
echo "ray-check: ray_sweep.py (3 shards, 2 CPUs): $((SECONDS - t0)) s"
for f in runs.csv traces.csv summary.json sweep.json; do
  cmp "$work/unsharded/$f" "$work/merged/$f"
done
diff <(ls "$work/unsharded/kept") <(ls "$work/merged/kept")
rows=$(($(wc -l < "$work/merged/runs.csv") - 1))
[ "$rows" -eq 48 ] || { echo "ray-check: $rows rows, expected 48" >&2; exit 1; }
echo "ray-check: merged Ray shards = unsharded run ($rows rows)"
