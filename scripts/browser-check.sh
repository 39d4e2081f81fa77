#!/usr/bin/env bash
# Browser test of animation.html: simulates the Panda example (fixtures/panda-sine-payload.toml,
# 10 s) with the already-built optctl binary, then drives its animation.html in headless
# Chromium (tests/browser/animation.mjs: no console error, a canvas that is not blank, the
# joint angles at t = 5 s equal trajectory.csv's). Installs Debian's chromium if missing.
#
#   bash scripts/browser-check.sh            # OPTCTL=path/to/optctl to choose the binary
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v chromium > /dev/null; then
  apt-get update -q
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q chromium chromium-driver
fi
bin=${OPTCTL:-target/debug/optctl}
[ -x "$bin" ] || cargo build -q -p optctl
out=target/browser-check
rm -rf "$out"
mkdir -p "$out"
"$bin" simulate fixtures/panda-sine-payload.toml --out "$out/panda" --quiet > "$out/simulate.txt"
ls -l "$out/panda/animation.html"
(cd tests/browser && npm ci --no-audit --no-fund --loglevel=error)
node tests/browser/animation.mjs "$out/panda/animation.html" "$out/panda/trajectory.csv" \
  "$out/panda-animation.png"
