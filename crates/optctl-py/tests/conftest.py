"""Shared fixtures of the optctl Python tests: the repository root, the Panda model, the
`optctl` command line (the reference the package must agree with) and helpers."""

from __future__ import annotations

import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

import optctl

ROOT = pathlib.Path(__file__).resolve().parents[3]
FIXTURES = ROOT / "fixtures"
PANDA = FIXTURES / "panda_arm.urdf"


def rel_err(a, b) -> float:
    """max |a - b| / max |b| (absolute when b is zero)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    scale = np.abs(b).max() if b.size else 0.0
    err = np.abs(a - b).max() if b.size else 0.0
    return float(err / scale) if scale > 0 else float(err)


@pytest.fixture(autouse=True)
def at_root(monkeypatch):
    """Tests name fixtures relative to the repository root, as the command line does."""
    monkeypatch.chdir(ROOT)


@pytest.fixture(scope="session")
def panda() -> optctl.Model:
    return optctl.Model.from_urdf(PANDA)


@pytest.fixture(scope="session")
def rng() -> np.random.Generator:
    return np.random.default_rng(20260101)


@pytest.fixture(scope="session")
def cli() -> pathlib.Path:
    """The `optctl` binary: $OPTCTL_CLI, else built by cargo (debug profile)."""
    env = os.environ.get("OPTCTL_CLI")
    if env:
        return pathlib.Path(env)
    subprocess.run(["cargo", "build", "-q", "-p", "optctl"], cwd=ROOT, check=True)
    meta = subprocess.run(
        ["cargo", "metadata", "--format-version", "1", "--no-deps"],
        cwd=ROOT, check=True, capture_output=True, text=True,
    )
    return pathlib.Path(json.loads(meta.stdout)["target_directory"]) / "debug" / "optctl"


def run_cli(cli: pathlib.Path, *args: str) -> str:
    """Runs the command line, returns stdout (fails the test on a non-zero exit)."""
    p = subprocess.run([str(cli), *args], cwd=ROOT, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return p.stdout


def panda_states(model: optctl.Model, rng: np.random.Generator, count: int):
    """Random states within the joint limits; velocities, accelerations in [-2, 2]."""
    lim = model.limits
    lo, hi = lim["lower"], lim["upper"]
    lo = np.where(np.isfinite(lo), lo, -np.pi)
    hi = np.where(np.isfinite(hi), hi, np.pi)
    n = model.dof
    q = rng.uniform(lo, hi, size=(count, n))
    qd = rng.uniform(-2, 2, size=(count, n))
    qdd = rng.uniform(-2, 2, size=(count, n))
    return q, qd, qdd
