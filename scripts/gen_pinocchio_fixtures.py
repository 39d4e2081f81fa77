#!/usr/bin/env python3
"""Reference dynamics from Pinocchio for the optctl-dyn comparison tests.

Development tool only: the JSON it writes is committed, and no test or CI job runs Python.

    python3 -m venv /tmp/pinvenv && /tmp/pinvenv/bin/pip install pin==4.1.0
    /tmp/pinvenv/bin/python scripts/gen_pinocchio_fixtures.py      # from the repository root

For each robot it writes fixtures/pinocchio/<robot>.json with seeded random states and, at
each state, Pinocchio's

    tau       rnea(q, qd, qdd)
    M         crba(q), symmetrized (Pinocchio fills the upper triangle)
    C         computeCoriolisMatrix(q, qd)
    G         computeGeneralizedGravity(q)
    Mdot      sum_k dM/dq_k qd_k, from computeRNEADerivatives: the column j of Mdot is
              (dtau/dq(q, 0, e_j) - dtau/dq(q, 0, 0)) qd, since tau(q, 0, a) = M(q) a + G(q).
              Checked against C + C' (which Pinocchio's C satisfies) before writing.
    regressor computeJointTorqueRegressor(q, qd, qdd), n x 10n, with regressor @ params = tau

and per body the dynamic parameters `params` (Inertia.toDynamicParameters()).

Conventions, checked here and relied on by the Rust tests:

- Joint order. Pinocchio orders joints depth-first, but visits the children of a link in the
  order of urdfdom's joint map, i.e. sorted by joint *name*; optctl uses document order. The
  JSON keeps Pinocchio's order and lists `joint_names`; the tests map by name. Every array
  (q, qd, qdd, tau, rows/columns of M, C, Mdot, G, regressor rows, params blocks) is in
  Pinocchio's joint order.
- Configuration. `q` holds joint angles/positions (one per joint). Pinocchio represents a
  continuous joint by (cos q, sin q) (nq = 2); the script converts.
- Fixed joints. Pinocchio merges links attached by fixed joints into the parent joint's
  body (parallel-axis theorem, rotated inertial frames), and links fixed to the root into
  the universe, like optctl.
- Parameters. Pinocchio's toDynamicParameters() is
  [m, m c_x, m c_y, m c_z, I_xx, I_xy, I_yy, I_xz, I_yz, I_zz] with the inertia about the
  joint frame origin in the joint frame (I = I_c + m S(c)' S(c)), the joint frame being the
  URDF child-link frame: the same order and frame as optctl's theta, so the mapping is the
  identity per body (after the joint permutation). The regressor's columns follow it.
- Gravity: model.gravity, [0, 0, -9.81] by default.
"""

import json
import os
import sys

import numpy as np
import pinocchio as pin

ROBOTS = {
    "panda_arm": "fixtures/panda_arm.urdf",
    "ur5_robot": "fixtures/ur5_robot.urdf",
    "branched_mixed": "fixtures/urdf-extra/branched_mixed.urdf",
    "serial_prismatic": "fixtures/urdf-extra/serial_prismatic.urdf",
    "chain12": "fixtures/urdf-extra/chain12.urdf",
    "tolerant_loading": "fixtures/urdf-extra/tolerant_loading.urdf",
}
NSTATES = 24
SEED = 20240601


def q_pin(model, q):
    """Joint angles (one per joint) to Pinocchio's configuration vector."""
    out = np.zeros(model.nq)
    for i in range(1, model.njoints):
        j = model.joints[i]
        x = q[j.idx_v]
        if j.nq == 2:
            out[j.idx_q:j.idx_q + 2] = [np.cos(x), np.sin(x)]
        else:
            out[j.idx_q] = x
    return out


def sample(model, rng):
    n = model.nv
    q = np.zeros(n)
    for i in range(1, model.njoints):
        j = model.joints[i]
        lo, hi = -np.pi, np.pi
        if j.nq == 1:
            a, b = model.lowerPositionLimit[j.idx_q], model.upperPositionLimit[j.idx_q]
            if np.isfinite(a) and np.isfinite(b) and abs(a) < 1e10 and abs(b) < 1e10 and b > a:
                lo, hi = a, b
        q[j.idx_v] = rng.uniform(lo, hi)
    qd = rng.uniform(-2.0, 2.0, n)
    qdd = rng.uniform(-2.0, 2.0, n)
    return q, qd, qdd


def mdot(model, data, qp, qd):
    n = model.nv
    z = np.zeros(n)
    pin.computeRNEADerivatives(model, data, qp, z, z)
    base = np.array(data.dtau_dq)
    out = np.zeros((n, n))
    for j in range(n):
        e = np.zeros(n)
        e[j] = 1.0
        pin.computeRNEADerivatives(model, data, qp, z, e)
        out[:, j] = (np.array(data.dtau_dq) - base) @ qd
    return out


def rows(a):
    return [list(map(float, r)) for r in np.atleast_2d(a)]


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    os.chdir(root)
    os.makedirs("fixtures/pinocchio", exist_ok=True)
    for name, path in ROBOTS.items():
        model = pin.buildModelFromUrdf(path)
        data = model.createData()
        n = model.nv
        assert all(model.joints[i].nv == 1 for i in range(1, model.njoints))
        names = list(model.names)[1:]
        params = [list(map(float, model.inertias[i].toDynamicParameters()))
                  for i in range(1, model.njoints)]
        theta = np.concatenate([model.inertias[i].toDynamicParameters()
                                for i in range(1, model.njoints)])
        rng = np.random.default_rng(SEED + sum(map(ord, name)))
        states = []
        worst = {"Y theta - tau": 0.0, "Mdot - (C + C')": 0.0}
        for _ in range(NSTATES):
            q, qd, qdd = sample(model, rng)
            qp = q_pin(model, q)
            tau = pin.rnea(model, data, qp, qd, qdd).copy()
            M = pin.crba(model, data, qp).copy()
            M = np.triu(M) + np.triu(M, 1).T
            C = pin.computeCoriolisMatrix(model, data, qp, qd).copy()
            G = pin.computeGeneralizedGravity(model, data, qp).copy()
            Y = pin.computeJointTorqueRegressor(model, data, qp, qd, qdd).copy()
            Md = mdot(model, data, qp, qd)
            scale = max(1.0, np.abs(Md).max())
            worst["Mdot - (C + C')"] = max(worst["Mdot - (C + C')"],
                                           np.abs(Md - C - C.T).max() / scale)
            worst["Y theta - tau"] = max(worst["Y theta - tau"],
                                         np.abs(Y @ theta - tau).max() / max(1.0, np.abs(tau).max()))
            states.append({
                "q": list(map(float, q)), "qd": list(map(float, qd)), "qdd": list(map(float, qdd)),
                "tau": list(map(float, tau)), "M": rows(M), "C": rows(C), "G": list(map(float, G)),
                "Mdot": rows(Md), "regressor": rows(Y),
            })
        for k, v in worst.items():
            if v > 1e-10:
                sys.exit(f"{name}: Pinocchio self-check failed: {k} = {v:e}")
        doc = {
            "robot": name,
            "urdf": path,
            "pinocchio_version": pin.__version__,
            "generator": "scripts/gen_pinocchio_fixtures.py",
            "seed": SEED,
            "gravity": list(map(float, model.gravity.linear)),
            "joint_names": names,
            "joint_order": "Pinocchio's: depth-first, children of a link sorted by joint name",
            "param_order": "per body [m, mcx, mcy, mcz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz], "
                           "inertia about the joint frame origin, in the joint frame",
            "params": params,
            "self_check": worst,
            "states": states,
        }
        out = f"fixtures/pinocchio/{name}.json"
        # One line per key and per state: diffable, and far smaller than indenting numbers.
        states_json = ",\n  ".join(json.dumps(s, separators=(",", ":")) for s in doc.pop("states"))
        head = ",\n ".join(f"{json.dumps(k)}: {json.dumps(v)}" for k, v in doc.items())
        with open(out, "w") as f:
            f.write("{\n " + head + ',\n "states": [\n  ' + states_json + "\n ]\n}\n")
        print(f"{out}: n = {n}, {NSTATES} states, joints {names}, self-check {worst}")


if __name__ == "__main__":
    main()
