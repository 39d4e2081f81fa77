#!/usr/bin/env python3
"""Reference dynamics from Pinocchio for the optctl-dyn comparison tests.

Development tool only: the JSON it writes is committed, and no test or CI job runs Python.
The computations are in scripts/pinocchio_ref.py (shared with scripts/gen_corpus_fixtures.py
and scripts/urdf_corpus.py).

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

import os
import sys

import numpy as np
import pinocchio as pin

from pinocchio_ref import dump, record, sample, self_check, terms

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
        rng = np.random.default_rng(SEED + sum(map(ord, name)))
        states = []
        worst = {"Y theta - tau": 0.0, "Mdot - (C + C')": 0.0}
        for _ in range(NSTATES):
            q, qd, qdd = sample(model, rng)
            t = terms(model, data, q, qd, qdd)
            for k, v in self_check(model, t).items():
                worst[k] = max(worst[k], v)
            states.append(record({"q": q, "qd": qd, "qdd": qdd, **t}))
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
        dump(doc, out)
        print(f"{out}: n = {n}, {NSTATES} states, joints {names}, self-check {worst}")


if __name__ == "__main__":
    main()
