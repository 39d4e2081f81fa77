#!/usr/bin/env bash
# The Python package: builds the wheel of crates/optctl-py once, installs it into a fresh
# venv with its test dependencies (maturin, numpy, pytest, mujoco, mypy from PyPI), checks
# the type stubs against the module (mypy's stubtest) and runs the pytest suite
# (crates/optctl-py/tests) against it and the `optctl` command line. The MuJoCo example
# runs shortened to 2 s (OPTCTL_MUJOCO_DURATION).
#
# The wheel is built in the workspace's dev profile (opt-level 1, dependencies at 2), so
# that it reuses what `cargo test --workspace` compiled; `pip install crates/optctl-py`
# builds the release profile.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
target=${CARGO_TARGET_DIR:-$root/target}
venv=$target/python-check/venv
wheels=$target/python-check/wheels
rm -rf "$venv" "$wheels"
python3 -m venv "$venv"
py=$venv/bin/python
"$py" -m pip install -q --disable-pip-version-check "maturin>=1.9.4,<2" numpy pytest mujoco mypy
"$venv/bin/maturin" build -q -m crates/optctl-py/Cargo.toml -i "$py" --strip -o "$wheels"
"$py" -m pip install -q --disable-pip-version-check --no-deps "$wheels"/optctl-*.whl
# The type stubs describe the module as it is.
(cd "$target" && "$py" -m mypy.stubtest optctl)
cargo build -q -p optctl
OPTCTL_CLI=$target/debug/optctl OPTCTL_MUJOCO_DURATION=2 \
  "$py" -m pytest -q -p no:cacheprovider crates/optctl-py/tests
