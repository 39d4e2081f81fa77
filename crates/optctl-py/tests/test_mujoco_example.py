"""examples/python/mujoco_adaptive.py, shortened: the adaptive law from Python on the
MuJoCo plant agrees with optctl.simulate in sampled-data mode to 1e-4 rad (in practice to
rounding, see the example's docstring)."""

from __future__ import annotations

import importlib.util
import os

import numpy as np
import pytest

from conftest import ROOT

pytest.importorskip("mujoco")


def load_example():
    path = ROOT / "examples" / "python" / "mujoco_adaptive.py"
    spec = importlib.util.spec_from_file_location("mujoco_adaptive", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_mujoco_agrees_with_optctl_simulate():
    duration = float(os.environ.get("OPTCTL_MUJOCO_DURATION", "2.0"))
    ex = load_example()
    r = ex.run(duration)
    mj, sim = r["mujoco"], r["optctl"]
    steps = int(round(duration / ex.CONTROL_DT))
    assert mj["q"].shape == sim["q"].shape == (steps + 1, 7)
    assert np.allclose(mj["t"], sim["t"], rtol=0, atol=1e-12)
    print(f"max |q_MuJoCo - q_optctl| over {duration} s: {r['max_dq']:.3e} rad")
    assert r["max_dq"] <= 1e-4
    assert r["max_dthetahat"] <= 1e-6
    # The law learns the payload's mass (the plant's link 7 is 2 kg heavier).
    m_true = mj["theta_true"][0]
    assert abs(mj["thetahat"][-1, 0] - m_true) < abs(mj["thetahat"][0, 0] - m_true)
    # The example's command line, without the figure.
    assert ex.main(["--duration", "0.2", "--no-plot"]) == 0
