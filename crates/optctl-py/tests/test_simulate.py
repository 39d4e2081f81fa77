"""optctl.simulate gives the numbers of `optctl simulate`: summary.json equal, every
column of trajectory.csv to its 13 printed digits; dicts and TOML text run as the file
does; the sampled-data mode holds the torque and advances thetahat as AdaptiveLaw.step."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest

import optctl
from conftest import FIXTURES, ROOT, run_cli

SCENARIOS = [
    "crates/optctl-sim/scenarios/paper-fig3.toml",
    "crates/optctl-sim/scenarios/paper-fig4.toml",
    "fixtures/panda-sine-payload.toml",
    "fixtures/panda-gripper-adaptive.toml",
]

K_THETA = [0.5, 5.0, 5.0, 5.0, 50.0, 50.0, 50.0, 50.0, 50.0, 50.0]
COLUMNS = {"V": "V", "V_X": "V_X", "J": "J", "J_eq52": "J_eq52", "J_star": "J_star", "L": "L",
           "dVdt": "dVdt", "dVXdt": "dVXdt"}


@pytest.mark.parametrize("path", SCENARIOS)
def test_equals_the_cli(cli, tmp_path, path):
    run_cli(cli, "simulate", path, "--out", str(tmp_path), "--quiet")
    r = optctl.simulate(ROOT / path)
    summary = json.loads((tmp_path / "summary.json").read_text())
    # summary.json adds the run's joints, effort limits and named estimates.
    assert {k: summary[k] for k in r["summary"]} == r["summary"]
    assert summary["joints"] == r["joint_names"]
    assert [p["name"] for p in summary["thetahat"]] == r["theta_names"]
    with open(tmp_path / "trajectory.csv") as f:
        rows = list(csv.reader(f))
    head, data = rows[0], np.array(rows[1:], dtype=float)
    col = {h: k for k, h in enumerate(head)}
    n, p = r["q"].shape[1], r["thetahat"].shape[1]
    assert len(r["t"]) == len(data) and len(r["joint_names"]) == n

    def close(ours, theirs):
        ours, theirs = np.asarray(ours), np.asarray(theirs)
        assert ours.shape == theirs.shape
        assert np.all(np.abs(ours - theirs) <= 1e-12 * np.abs(theirs) + 1e-300), (ours, theirs)

    close(r["t"], data[:, col["t"]])
    for base in ("q", "qd", "q_r", "tau", "u"):
        close(r[base], data[:, [col[f"{base}[{name}]"] for name in r["joint_names"]]])
    for key, h in COLUMNS.items():
        close(r[key], data[:, col[h]])
    assert r["thetahat"].shape == (len(data), p)
    if p:
        close(r["thetahat"], data[:, [col[f"thetahat_{s}"] for s in r["theta_names"]]])
    assert r["joint_names"] and r["name"] == r["name"].strip()
    assert isinstance(r["design"], optctl.Design)


def test_dict_and_toml_text_equal_the_file():
    path = ROOT / "crates/optctl-sim/scenarios/paper-fig4.toml"
    tomllib = pytest.importorskip("tomllib")
    text = path.read_text()
    d = tomllib.loads(text)
    d["weights"]["Q"] = np.float64(100.0)  # numpy values are accepted
    d["initial"]["q"] = np.array(d["initial"]["q"])
    d["reference"]["comment"] = None  # None leaves a key out
    r_file = optctl.simulate(path)
    for r in (optctl.simulate(d), optctl.simulate_toml(text)):
        for k in ("t", "q", "qd", "tau", "V", "J", "thetahat"):
            assert np.array_equal(r[k], r_file[k])
        assert r["summary"] == r_file["summary"]


def test_sampled_data_mode_is_the_step_loop(panda):
    """The Panda under the adaptive law at 1 kHz (zero-order hold), integrated here by
    RK4 with the step = the period: torque and estimate held as AdaptiveLaw.step holds
    them, so both runs agree to rounding."""
    dt, steps = 1e-3, 400
    offset = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])
    payload = {"body": "panda_link7", "mass": 1.5, "com": [0.0, 0.0, 0.1]}
    scenario = {
        "duration": dt * steps, "log_rate": 1 / dt,
        "plant": {"model": "urdf", "urdf": str(FIXTURES / "panda_arm.urdf"), "payload": [payload]},
        "controller": {"law": "adaptive", "unknown": ["panda_link7"], "k_theta": K_THETA,
                       "model": {"model": "urdf", "urdf": str(FIXTURES / "panda_arm.urdf"),
                                 "payload": []}},
        "weights": {"Q": [10.0] * 7 + [1000.0] * 7, "R": 0.1},
        "reference": {"type": "hold", "q": (offset + 0.2).tolist()},
        "initial": {"q": offset.tolist()},
        "integrator": {"method": "rk4", "h": dt, "control_rate": 1 / dt},
    }
    sim = optctl.simulate(scenario)
    law = optctl.AdaptiveLaw(panda, np.diag([10.0] * 7 + [1000.0] * 7), 0.1, ["panda_link7"], K_THETA)
    com = np.array(payload["com"])
    theta = panda.params.copy()
    theta[60] += payload["mass"]
    theta[61:64] += payload["mass"] * com
    I = payload["mass"] * (com @ com * np.eye(3) - np.outer(com, com))
    theta[64:70] += [I[0, 0], I[0, 1], I[1, 1], I[0, 2], I[1, 2], I[2, 2]]
    plant = panda.with_params(theta)
    q, qd = offset.copy(), np.zeros(7)
    ref = (offset + 0.2, np.zeros(7), np.zeros(7))
    for k in range(steps):
        assert np.abs(q - sim["q"][k]).max() < 1e-10
        assert np.abs(law.thetahat - sim["thetahat"][k]).max() < 1e-10
        tau = law.step(dt, q, qd, *ref)
        f = lambda x, v: plant.forward_dynamics(x, v, tau)
        k1q, k1v = qd, f(q, qd)
        k2q, k2v = qd + dt / 2 * k1v, f(q + dt / 2 * k1q, qd + dt / 2 * k1v)
        k3q, k3v = qd + dt / 2 * k2v, f(q + dt / 2 * k2q, qd + dt / 2 * k2v)
        k4q, k4v = qd + dt * k3v, f(q + dt * k3q, qd + dt * k3v)
        q = q + dt / 6 * (k1q + 2 * k2q + 2 * k3q + k4q)
        qd = qd + dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
    assert np.abs(q - sim["q"][steps]).max() < 1e-10
    assert np.abs(sim["q"][-1] - ref[0]).max() < np.abs(offset - ref[0]).max()
