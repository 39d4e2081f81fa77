"""optctl.synthesize gives the numbers of `optctl synth --json` (Theorem 1 generalized,
eqs 22-26, and eqs 29-32 with S)."""

from __future__ import annotations

import json

import numpy as np
import pytest

import optctl
from conftest import FIXTURES, rel_err, run_cli


def weights(path):
    if path.suffix == ".json":
        return json.loads(path.read_text())
    tomllib = pytest.importorskip("tomllib")
    return tomllib.loads(path.read_text())


@pytest.mark.parametrize("name", ["paper.toml", "coupled.toml", "cross_term.json"])
def test_equals_the_cli(cli, name):
    path = FIXTURES / "synth" / name
    ref = json.loads(run_cli(cli, "synth", str(path), "--json"))
    w = weights(path)
    d = optctl.synthesize(w["Q"], w["R"], w.get("S"))
    assert d.as_dict() == ref
    assert d.T11.tolist() == ref["T11"] and d.T12.tolist() == ref["T12"] and d.K.tolist() == ref["K"]
    assert d.residual == ref["residual"] and d.scalar_t11 == ref["scalar_t11"]
    assert d.method == ref["method"] == "general-care"
    assert d.residual < 1e-10
    n = d.n
    assert d.T0.shape == (2 * n, 2 * n) and np.array_equal(d.T0[n:, n:], np.eye(n))
    assert np.array_equal(d.Q, np.asarray(w["Q"])) and np.array_equal(d.R, np.asarray(w["R"]))
    assert (d.S is None) == ("S" not in w)


def test_paper_example():
    """Q = 100 I, R = 0.02 I: T11 = T12 = sqrt(2) I, K = 100 I (the erratum of eq 59)."""
    d = optctl.synthesize(100.0, np.diag([0.02, 0.02]))
    assert rel_err(d.T11, np.sqrt(2) * np.eye(2)) < 1e-14
    assert rel_err(d.T12, np.sqrt(2) * np.eye(2)) < 1e-14
    assert rel_err(d.K, 100 * np.eye(2)) < 1e-13
    assert d.scalar_t11 == pytest.approx(np.sqrt(2), rel=1e-15)
    # u* = -R^-1 B'T0 x~ (eq 23): the gain is R^-1 [T11 T12].
    assert rel_err(d.gain, 50 * np.hstack([d.T11, d.T12])) < 1e-14


def test_weight_forms_agree():
    """A number (times I), a diagonal and a matrix give the same design."""
    full = optctl.synthesize(np.diag([10.0] * 3 + [1000.0] * 3), 0.1 * np.eye(3))
    diag = optctl.synthesize([10.0] * 3 + [1000.0] * 3, [0.1] * 3)
    mixed = optctl.synthesize(np.diag([10.0] * 3 + [1000.0] * 3), 0.1)
    for d in (diag, mixed):
        assert np.array_equal(d.T11, full.T11) and np.array_equal(d.K, full.K)
    assert full.scalar_t11 == pytest.approx(1.0, rel=1e-15)
    assert rel_err(full.T12, 10 * np.eye(3)) < 1e-13
    general = optctl.synthesize(np.diag([10.0] * 3 + [1000.0] * 3), np.diag([0.1, 0.2, 0.3]))
    assert general.scalar_t11 is None
