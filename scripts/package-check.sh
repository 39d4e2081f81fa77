#!/usr/bin/env bash
# Packages every publishable crate (`cargo package --workspace`, which builds each packaged
# crate on its own), then builds and runs scripts/consumer against the unpacked .crate
# files (crates.io patched to them), so nothing resolves to the workspace paths.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
# Cargo unpacks the packaged crates of its temporary local registry under
# ~/.cargo/registry/src/<hash>/ and reuses an unpacked optctl-*-<version> from an earlier
# run even when its sources changed: remove those so every run verifies the sources of now.
cargo_home=${CARGO_HOME:-$HOME/.cargo}
for d in "$cargo_home"/registry/src/*/optctl-*; do
  case "$d" in */index.crates.io-*) continue ;; esac
  [ -e "$d" ] && rm -rf "$d"
done
# optctl-py is a Python wheel (publish = false), built and tested by the Python stage.
cargo package --workspace --exclude xtask --exclude optctl-py --allow-dirty
work=$root/target/consumer
rm -rf "$work"
mkdir -p "$work/crates"
cp -r scripts/consumer/. "$work/"
for f in target/package/optctl-*.crate; do
  tar -xzf "$f" -C "$work/crates"
done
{
  echo
  echo "[patch.crates-io]"
  for d in "$work"/crates/*/; do
    name=$(basename "$d" | sed -E 's/-[0-9]+\.[0-9]+\.[0-9]+$//')
    # The CLI crate is packaged and verified above; the consumer uses the libraries.
    [ "$name" = optctl ] && continue
    echo "$name = { path = \"$d\" }"
  done
} >> "$work/Cargo.toml"
# Same dependency versions as the workspace.
cp Cargo.lock "$work/Cargo.lock"
cd "$work"
CARGO_TARGET_DIR=$root/target cargo run
