#!/usr/bin/env bash
# Writes fixtures/so100-hold-dopri5.json: the SO-100 hold of fixtures/so100-hold.toml
# integrated by Dormand-Prince 5(4) at rtol = 1e-12, atol = 1e-15 (the reference of
# crates/optctl-sim/tests/stiff.rs for method = "auto"). Needs a release build:
#   cargo build --release -p optctl && scripts/so100_reference.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cp "$root/fixtures/corpus/so100.urdf" "$tmp/"
sed 's#corpus/so100.urdf#so100.urdf#' "$root/fixtures/so100-hold.toml" > "$tmp/ref.toml"
printf '\n[integrator]\nmethod = "dopri5"\nrtol = 1e-12\natol = 1e-15\n' >> "$tmp/ref.toml"
"$root/target/release/optctl" simulate "$tmp/ref.toml" --out "$tmp/out" >&2
python3 - "$tmp/out/trajectory.csv" "$root/fixtures/so100-hold-dopri5.json" <<'PY'
import csv, json, sys
n = 6
rows = []
with open(sys.argv[1]) as f:
    r = csv.reader(f)
    next(r)
    for line in r:
        v = [float(x) for x in line]
        rows.append({"t": v[0], "q": v[1:1 + n], "qd": v[1 + n:1 + 2 * n]})
doc = {
    "about": "SO-100 hold (fixtures/so100-hold.toml), Dormand-Prince 5(4) at rtol 1e-12, "
    "atol 1e-15; q and qd at the log times; written by scripts/so100_reference.sh",
    "rows": rows,
}
with open(sys.argv[2], "w") as f:
    json.dump(doc, f, indent=0)
    f.write("\n")
PY
