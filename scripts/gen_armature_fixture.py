#!/usr/bin/env python3
"""Reference dynamics with rotor armature from Pinocchio, for crates/optctl-dyn/tests/armature.rs.

Development tool only: the JSON it writes is committed, and no test or CI job runs Python.

    /work/pinvenv/bin/python scripts/gen_armature_fixture.py      # from the repository root

Pinocchio's `model.armature` (one value per velocity coordinate) adds diag(armature) to the
joint-space inertia in rnea, crba and aba. For panda_arm with a nonzero armature vector and
seeded random states it writes fixtures/pinocchio/panda_arm_armature.json with, per state,

    tau   rnea(q, qd, qdd)               = (M + A) qdd + C qd + G
    M     crba(q), symmetrized           = M + A
    qdd_aba, tau_aba   aba(q, qd, tau_aba) = (M + A)^-1 (tau_aba - C qd - G)

panda_arm is a serial chain, so Pinocchio's joint order is the document order; the JSON
lists `joint_names` and the test maps by name all the same.
"""

import json
import os

import numpy as np
import pinocchio as pin

URDF = "fixtures/panda_arm.urdf"
OUT = "fixtures/pinocchio/panda_arm_armature.json"
ARMATURE = [0.3, 0.25, 0.2, 0.15, 0.1, 0.05, 0.02]
NSTATES = 12
SEED = 20261216


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    os.chdir(root)
    model = pin.buildModelFromUrdf(URDF)
    n = model.nv
    assert n == len(ARMATURE) and model.nq == n
    model.armature = np.array(ARMATURE)
    data = model.createData()
    rng = np.random.default_rng(SEED)
    states = []
    for _ in range(NSTATES):
        q = rng.uniform(-1.5, 1.5, n)
        qd = rng.uniform(-2.0, 2.0, n)
        qdd = rng.uniform(-3.0, 3.0, n)
        tau_aba = rng.uniform(-20.0, 20.0, n)
        tau = pin.rnea(model, data, q, qd, qdd).copy()
        m = pin.crba(model, data, q).copy()
        m = np.triu(m) + np.triu(m, 1).T
        qdd_aba = pin.aba(model, data, q, qd, tau_aba).copy()
        # Self-check: the armature is in all three (rnea and crba agree, aba inverts rnea).
        bias = pin.rnea(model, data, q, qd, np.zeros(n))
        assert np.abs(m @ qdd + bias - tau).max() < 1e-9
        assert np.abs(m @ qdd_aba + bias - tau_aba).max() < 1e-9
        states.append({
            "q": q.tolist(), "qd": qd.tolist(), "qdd": qdd.tolist(), "tau": tau.tolist(),
            "M": m.tolist(), "tau_aba": tau_aba.tolist(), "qdd_aba": qdd_aba.tolist(),
        })
    doc = {
        "generator": "scripts/gen_armature_fixture.py",
        "pinocchio": pin.__version__,
        "urdf": URDF,
        "joint_names": list(model.names)[1:],
        "armature": ARMATURE,
        "states": states,
    }
    with open(OUT, "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
