"""The rigid-body terms of eq (1), Mdot and the regressors equal the committed Pinocchio
4.1 fixtures (1e-12 relative) and the `optctl dynamics` / `optctl regressor` output of
the Rust command line (exactly: both print the shortest round-trip decimal)."""

from __future__ import annotations

import json

import numpy as np
import pytest

import optctl
from conftest import FIXTURES, ROOT, rel_err, run_cli

ROBOTS = ["panda_arm", "ur5_robot", "serial_prismatic", "branched_mixed", "chain12"]
TOL = 1e-12


def load_fixture(name: str):
    doc = json.loads((FIXTURES / "pinocchio" / f"{name}.json").read_text())
    model = optctl.Model.from_urdf(ROOT / doc["urdf"])
    # perm[k]: our index of Pinocchio's joint k.
    perm = [model.joint_names.index(j) for j in doc["joint_names"]]
    return doc, model, perm


@pytest.mark.parametrize("name", ROBOTS)
def test_terms_match_pinocchio(name):
    doc, model, perm = load_fixture(name)
    n = model.dof
    assert model.gravity.tolist() == doc["gravity"]
    theta = model.params.reshape(n, 10)
    assert rel_err(theta[perm], doc["params"]) < TOL
    P = np.ix_(perm, perm)
    cols = np.concatenate([np.arange(10 * perm[k], 10 * perm[k] + 10) for k in range(n)])

    def ours(v):
        out = np.empty(n)
        out[perm] = v
        return out

    for st in doc["states"]:
        q, qd, qdd = ours(st["q"]), ours(st["qd"]), ours(st["qdd"])
        assert rel_err(model.rnea(q, qd, qdd)[perm], st["tau"]) < TOL
        assert rel_err(model.generalized_gravity(q)[perm], st["G"]) < TOL
        assert rel_err(model.mass_matrix(q)[P], st["M"]) < TOL
        assert rel_err(model.coriolis(q, qd)[P], st["C"]) < TOL
        assert rel_err(model.mdot(q, qd)[P], st["Mdot"]) < TOL
        assert rel_err(model.regressor(q, qd, qdd)[perm][:, cols], st["regressor"]) < TOL


def test_identities(panda, rng):
    """Y theta = tau, Mdot = C + C', forward dynamics inverts the RNEA, the Slotine-Li and
    paper regressors reduce to their definitions (eq 47)."""
    from conftest import panda_states

    q, qd, qdd = panda_states(panda, rng, 5)
    theta = panda.params
    for k in range(5):
        tau = panda.rnea(q[k], qd[k], qdd[k])
        M, C = panda.mass_matrix(q[k]), panda.coriolis(q[k], qd[k])
        G, Md = panda.generalized_gravity(q[k]), panda.mdot(q[k], qd[k])
        assert rel_err(panda.regressor(q[k], qd[k], qdd[k]) @ theta, tau) < 1e-12
        assert rel_err(M @ qdd[k] + C @ qd[k] + G, tau) < 1e-12
        assert rel_err(Md, C + C.T) < 1e-12
        assert rel_err(panda.forward_dynamics(q[k], qd[k], tau), qdd[k]) < 1e-9
        v, a, z = qdd[k][::-1].copy(), qd[k] * 0.5, q[k] * 0.3
        ysl = panda.regressor_slotine_li(q[k], qd[k], v, a)
        assert rel_err(ysl @ theta, M @ a + C @ v + G) < 1e-12
        t11 = 1.7
        yp = panda.regressor_paper(q[k], qd[k], a, z, t11)
        assert rel_err(yp @ theta, M @ a - 0.5 * Md @ z + t11 * (C @ qd[k] + G)) < 1e-12


def states_file(tmp_path, model, rng, fields):
    """A states file of the command line. Values have 10 decimals, so that every JSON
    reader parses them to the same double (serde_json's fast path is exact there)."""
    from conftest import panda_states

    q, qd, qdd = (np.round(x, 10) for x in panda_states(model, rng, 4))
    extra = {"v": qdd[::-1], "a": np.round(qd * 0.5, 10), "z": np.round(q * 0.3, 10)}
    vals = {"q": q, "qd": qd, "qdd": qdd, **extra}
    samples = [{f: vals[f][k].tolist() for f in fields} for k in range(4)]
    p = tmp_path / "states.json"
    p.write_text(json.dumps({"samples": samples}))
    return p, samples


def test_dynamics_equal_the_cli(tmp_path, cli, panda, rng):
    path, samples = states_file(tmp_path, panda, rng, ["q", "qd", "qdd"])
    out = json.loads(run_cli(cli, "dynamics", str(FIXTURES / "panda_arm.urdf"), "--states", str(path), "--json"))
    assert out["joints"] == panda.joint_names
    for s, ref in zip(samples, out["samples"]):
        q, qd, qdd = (np.array(s[f]) for f in ("q", "qd", "qdd"))
        assert panda.rnea(q, qd, qdd).tolist() == ref["tau"]
        assert panda.generalized_gravity(q).tolist() == ref["G"]
        assert panda.mass_matrix(q).tolist() == ref["M"]
        assert panda.coriolis(q, qd).tolist() == ref["C"]
        assert panda.mdot(q, qd).tolist() == ref["Mdot"]


@pytest.mark.parametrize("kind", ["standard", "slotine-li", "paper"])
def test_regressors_equal_the_cli(tmp_path, cli, panda, rng, kind):
    fields = {"standard": ["q", "qd", "qdd"], "slotine-li": ["q", "qd", "v", "a"], "paper": ["q", "qd", "a", "z"]}[kind]
    path, samples = states_file(tmp_path, panda, rng, fields)
    args = ["regressor", str(FIXTURES / "panda_arm.urdf"), "--states", str(path), "--kind", kind, "--json",
            "--unknown", "panda_link7,panda_link3.m"]
    if kind == "paper":
        args += ["--t11", "1.5"]
    out = json.loads(run_cli(cli, *args))
    assert out["param_names"] == panda.param_names
    assert out["params"] == panda.params.tolist()
    part = panda.partition(["panda_link7", "panda_link3.m"])
    assert out["unknown"] == part.unknown
    for s, ref in zip(samples, out["samples"]):
        x = [np.array(s[f]) for f in fields]
        if kind == "standard":
            y = panda.regressor(*x)
        elif kind == "slotine-li":
            y = panda.regressor_slotine_li(*x)
        else:
            y = panda.regressor_paper(*x, 1.5)
        assert (y + 0.0).tolist() == ref["Y"]
        psi, psi0 = part.split(y)
        assert (psi + 0.0).tolist() == ref["psi"]
        assert psi0.tolist() == ref["psi0"]


def test_partition(panda):
    part = panda.partition("panda_link7")
    assert part.unknown == [f"panda_link7.{s}" for s in ["m", "mcx", "mcy", "mcz", "Ixx", "Ixy", "Iyy", "Ixz", "Iyz", "Izz"]]
    assert part.unknown_indices.tolist() == list(range(60, 70))
    assert part.known_indices.tolist() == list(range(60))
    assert np.array_equal(part.known_values, panda.params[:60])
    theta = part.assemble(np.arange(10.0))
    assert np.array_equal(theta[:60], panda.params[:60]) and np.array_equal(theta[60:], np.arange(10.0))
    y = panda.regressor(np.full(7, 0.2), np.full(7, 0.1), np.full(7, -0.3))
    psi, psi0 = part.split(y)
    assert psi.shape == (7, 10) and psi0.shape == (7,)
    assert rel_err(psi @ panda.params[60:] + psi0, y @ panda.params) < 1e-12
    # A batch of regressors splits row by row.
    ys = np.stack([y, 2 * y])
    bpsi, bpsi0 = part.split(ys)
    assert np.array_equal(bpsi[1], part.split(2 * y)[0]) and np.array_equal(bpsi0[0], psi0)


def test_mimic_coupled_matches_pinocchio():
    """The Panda with its gripper: panda_finger_joint2 follows panda_finger_joint1; the
    coupled tau, M, G equal Pinocchio's mimic=True model."""
    doc = json.loads((FIXTURES / "pinocchio" / "corpus" / "panda.json").read_text())
    model = optctl.Model.from_urdf(ROOT / doc["urdf"], mimic="coupled")
    assert model.mimic_mode == "coupled"
    assert model.mimic == doc["mimic"]
    assert model.joint_names == doc["independent_joints"]
    assert model.all_joint_names[-2:] == ["panda_finger_joint1", "panda_finger_joint2"]
    full = doc["joint_names"]
    idx = [full.index(j) for j in model.joint_names]
    for st in doc["states"]:
        q, qd, qdd = (np.array(st[f])[idx] for f in ("q", "qd", "qdd"))
        ref = st["mimic_true"]
        assert rel_err(model.rnea(q, qd, qdd), ref["tau"]) < TOL
        assert rel_err(model.mass_matrix(q), ref["M"]) < TOL
        assert rel_err(model.generalized_gravity(q), ref["G"]) < TOL
    independent = optctl.Model.from_urdf(ROOT / doc["urdf"], mimic="independent")
    assert independent.dof == 9 and independent.mimic == [] and independent.mimic_mode == "independent"


def test_model_properties(panda):
    assert panda.dof == 7 and panda.num_params == 70 and panda.name == "panda"
    assert panda.joint_names == [f"panda_joint{i}" for i in range(1, 8)]
    assert panda.body_names == [f"panda_link{i}" for i in range(1, 8)]
    assert panda.param_names[60] == "panda_link7.m" and len(panda.param_names) == 70
    assert panda.params.shape == (70,) and panda.params.dtype == np.float64
    assert panda.warnings == [] and panda.mimic == []
    assert panda.limits["effort"].tolist() == [87.0] * 4 + [12.0] * 3
    # Gravity and parameters give new models.
    g = optctl.Model.from_urdf(FIXTURES / "panda_arm.urdf", gravity=(0.0, 0.0, 0.0))
    assert np.allclose(g.generalized_gravity(np.zeros(7)), 0.0)
    assert np.array_equal(panda.with_gravity([0, 0, 0]).generalized_gravity(np.full(7, 0.3)),
                          g.generalized_gravity(np.full(7, 0.3)))
    theta = panda.params.copy()
    theta[60] += 1.0
    heavier = panda.with_params(theta)
    assert heavier.params[60] == panda.params[60] + 1.0
    assert "panda" in repr(panda)
    text = (FIXTURES / "panda_arm.urdf").read_text()
    s = optctl.Model.from_urdf_string(text, source="mine.urdf")
    assert s.source == "mine.urdf" and np.array_equal(s.params, panda.params)


def test_strict_mode_is_accepted():
    """`strict` is accepted; a model that violates the triangle inequality is refused in
    strict mode with the reason."""
    m = optctl.Model.from_urdf(FIXTURES / "panda_arm.urdf", strict=True)
    assert m.warnings == []
    with pytest.raises(optctl.ModelError, match="triangle inequality"):
        optctl.Model.from_urdf(FIXTURES / "bad" / "inertia_triangle.urdf", strict=True)
    # Without strict mode it loads as written, the warning returned as data.
    lenient = optctl.Model.from_urdf(FIXTURES / "bad" / "inertia_triangle.urdf")
    assert len(lenient.warnings) == 1
    assert "link 'tip'" in lenient.warnings[0] and "triangle inequality" in lenient.warnings[0]
