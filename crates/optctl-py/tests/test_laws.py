"""The laws against their equations, computed here from the model's terms: the optimal
law (37) and (36), the adaptive law (48)-(49) with its explicit Euler step, z1 (12), V
(28) and V_X (50)."""

from __future__ import annotations

import numpy as np
import pytest

import optctl
from conftest import panda_states, rel_err

Q = np.diag([10.0] * 7 + [1000.0] * 7)


def sample(panda, rng):
    q, qd, qdd = panda_states(panda, rng, 2)
    return q[0], qd[0], q[0] + 0.1 * qd[1], qd[1], qdd[1]


def terms(model, q, qd):
    return (model.mass_matrix(q), model.coriolis(q, qd), model.generalized_gravity(q),
            model.mdot(q, qd))


def test_optimal_law_37(panda, rng):
    law = optctl.OptimalLaw(panda, Q, 0.1)
    d = law.design
    t11, T12 = d.scalar_t11, d.T12
    assert t11 == pytest.approx(1.0)
    assert law.z1 is None and law.V is None
    for _ in range(5):
        q, qd, q_r, qd_r, qdd_r = sample(panda, rng)
        M, C, G, Md = terms(panda, q, qd)
        qdt, qt = qd - qd_r, q - q_r
        z1 = t11 * qdt + T12 @ qt
        u = -np.linalg.solve(d.R, z1)
        tau = (M @ (t11 * qdd_r - T12 @ qdt) - 0.5 * Md @ z1 + u) / t11 + C @ qd + G
        assert rel_err(law.torque(q, qd, q_r, qd_r, qdd_r), tau) < 1e-12
        assert rel_err(law.z1, z1) < 1e-14
        assert law.V == pytest.approx(0.5 * z1 @ M @ z1 + 0.5 * qt @ d.K @ qt, rel=1e-12)


def test_optimal_law_36(panda, rng):
    """A non-scalar T11 (R not proportional to Q11^-1): the general law (36)."""
    law = optctl.OptimalLaw(panda, Q, np.diag([0.1, 0.2, 0.1, 0.3, 0.1, 0.1, 0.05]))
    d = law.design
    assert d.scalar_t11 is None
    for _ in range(3):
        q, qd, q_r, qd_r, qdd_r = sample(panda, rng)
        M, C, G, Md = terms(panda, q, qd)
        xt = np.concatenate([qd - qd_r, q - q_r])
        z1 = np.hstack([d.T11, d.T12]) @ xt
        u = -d.gain @ xt
        tau = (M @ qdd_r - M @ np.linalg.solve(d.T11, d.T12 @ xt[:7])
               + M @ np.linalg.solve(d.T11, np.linalg.solve(M, u - 0.5 * Md @ z1)) + C @ qd + G)
        assert rel_err(law.torque(q, qd, q_r, qd_r, qdd_r), tau) < 1e-10
        assert rel_err(law.z1, z1) < 1e-13


def test_adaptive_law_48_49(panda, rng):
    kt = np.diag(np.linspace(0.5, 5.0, 10))
    law = optctl.AdaptiveLaw(panda, Q, 0.1, unknown=["panda_link7"], k_theta=kt)
    assert law.unknown == [f"panda_link7.{s}" for s in "m mcx mcy mcz Ixx Ixy Iyy Ixz Iyz Izz".split()]
    assert law.unknown_indices == list(range(60, 70)) and np.array_equal(law.k_theta, kt)
    d = law.design
    t11, T12 = law.t11, d.T12
    part = panda.partition(law.unknown)
    th = panda.params[60:70] * 1.3  # a heavier link 7 (physical, so with_params takes it)
    law.thetahat = th
    assert np.array_equal(law.thetahat, th)
    for _ in range(5):
        q, qd, q_r, qd_r, qdd_r = sample(panda, rng)
        qdt, qt = qd - qd_r, q - q_r
        z1 = t11 * qdt + T12 @ qt
        a = t11 * qdd_r - T12 @ qdt
        psi, psi0 = part.split(panda.regressor_paper(q, qd, a, z1, t11))
        u = -np.linalg.solve(d.R, z1)
        tau = (psi @ th + psi0 + u) / t11
        dth = -np.linalg.solve(kt, psi.T @ z1)
        assert rel_err(law.torque(q, qd, q_r, qd_r, qdd_r), tau) < 1e-11
        assert rel_err(law.thetahat_dot(q, qd, q_r, qd_r, qdd_r), dth) < 1e-11
        assert np.array_equal(law.thetahat, th)  # torque and thetahat_dot leave it
        tau_step = law.step(1e-3, q, qd, q_r, qd_r, qdd_r)
        assert rel_err(tau_step, tau) < 1e-11
        assert rel_err(law.thetahat, th + 1e-3 * dth) < 1e-14
        # V (28) on the law's model with the estimates of the call; V_X (50).
        M = panda.with_params(part.assemble(th)).mass_matrix(q)
        V = 0.5 * z1 @ M @ z1 + 0.5 * qt @ d.K @ qt
        assert law.V == pytest.approx(V, rel=1e-12)
        truth = panda.params[60:70]
        assert law.V_X(truth) == pytest.approx(V + 0.5 * (th - truth) @ kt @ (th - truth), rel=1e-12)
        assert rel_err(law.z1, z1) < 1e-14
        law.thetahat = th  # back to the physical estimate for the next sample


def test_adaptive_with_true_parameters_is_the_optimal_law(panda, rng):
    """With thetahat = theta, (48) is (37)."""
    opt = optctl.OptimalLaw(panda, Q, 0.1)
    ada = optctl.AdaptiveLaw(panda, Q, 0.1, unknown="panda_link5", k_theta=1.0)
    assert np.array_equal(ada.thetahat, panda.params[40:50])
    for _ in range(3):
        x = sample(panda, rng)
        assert rel_err(ada.torque(*x), opt.torque(*x)) < 1e-12


def test_thetahat0_and_repr(panda):
    law = optctl.AdaptiveLaw(panda, Q, 0.1, ["panda_link7.m", "panda_link7.mcz"], [2.0, 3.0],
                             thetahat0=np.array([1.0, 0.05]))
    assert law.thetahat.tolist() == [1.0, 0.05] and law.k_theta.tolist() == [[2.0, 0.0], [0.0, 3.0]]
    assert "AdaptiveLaw" in repr(law) and "OptimalLaw" in repr(optctl.OptimalLaw(panda, Q, 0.1))
    assert law.model is not None and law.model.dof == 7 and law.dof == 7


def test_both_laws_are_a_law(panda, rng):
    """torque, z1 and V are the base class's: called as Law's on either law they give that
    law's (37) / (48) torque, z1 (12) and V (28) computed here; Law has no constructor and
    AdaptiveLaw's own methods refuse an OptimalLaw."""
    opt = optctl.OptimalLaw(panda, Q, 0.1)
    ada = optctl.AdaptiveLaw(panda, Q, 0.1, unknown="panda_link3", k_theta=1.0)
    assert isinstance(opt, optctl.Law) and isinstance(ada, optctl.Law)
    assert not isinstance(opt, optctl.AdaptiveLaw) and not isinstance(ada, optctl.OptimalLaw)
    d = opt.design
    t11, T12 = d.scalar_t11, d.T12
    q, qd, q_r, qd_r, qdd_r = sample(panda, rng)
    M, C, G, Md = terms(panda, q, qd)
    qdt, qt = qd - qd_r, q - q_r
    z1 = t11 * qdt + T12 @ qt
    tau = (M @ (t11 * qdd_r - T12 @ qdt) - 0.5 * Md @ z1 - np.linalg.solve(d.R, z1)) / t11 \
        + C @ qd + G
    V = 0.5 * z1 @ M @ z1 + 0.5 * qt @ d.K @ qt
    for law in (opt, ada):
        assert rel_err(optctl.Law.torque(law, q, qd, q_r, qd_r, qdd_r), tau) < 1e-11
        assert rel_err(optctl.Law.z1.__get__(law), z1) < 1e-14
        assert optctl.Law.V.__get__(law) == pytest.approx(V, rel=1e-12)
    with pytest.raises(TypeError):
        optctl.Law()
    with pytest.raises(TypeError):
        optctl.AdaptiveLaw.step(opt, 1e-3, q, qd, q_r, qd_r, qdd_r)


def test_adaptive_law_estimates_rotor_armature(panda, rng):
    """A rotor armature a_j of joint j adds a_j e_j e_j' to M (a Python model has none, so
    the estimate starts at 0): (48) gains a_j a[j] e_j / t11 with a = t11 qdd_r - T12 qd~,
    the armature column of psi is a[j] e_j, so (49) gives thetahat' = -a[j] z1[j] / k."""
    k = 2.0
    law = optctl.AdaptiveLaw(panda, Q, 0.1, unknown=["panda_joint3.armature"], k_theta=k)
    assert law.unknown == ["panda_joint3.armature"] and law.thetahat.tolist() == [0.0]
    rigid = optctl.OptimalLaw(panda, Q, 0.1)
    d = law.design
    t11, T12 = law.t11, d.T12
    for est in (0.0, 0.05, 0.2):
        law.thetahat = np.array([est])
        q, qd, q_r, qd_r, qdd_r = sample(panda, rng)
        qdt, qt = qd - qd_r, q - q_r
        z1 = t11 * qdt + T12 @ qt
        a = t11 * qdd_r - T12 @ qdt
        tau = rigid.torque(q, qd, q_r, qd_r, qdd_r)
        tau[2] += est * a[2] / t11
        assert rel_err(law.torque(q, qd, q_r, qd_r, qdd_r), tau) < 1e-12
        assert law.thetahat_dot(q, qd, q_r, qd_r, qdd_r)[0] == pytest.approx(-a[2] * z1[2] / k, rel=1e-12)
    with pytest.raises(optctl.ModelError):
        panda.partition(["panda_joint3.armature"])
