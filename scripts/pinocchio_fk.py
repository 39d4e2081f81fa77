#!/usr/bin/env python3
"""Reference link placements from Pinocchio for the optctl-dyn forward-kinematics test.

Development tool only: the JSON it writes is committed, and no test or CI job runs Python.

    /work/pinvenv/bin/python scripts/pinocchio_fk.py      # from the repository root (pin 4.1.0)

For each robot it writes fixtures/pinocchio/fk/<robot>.json: seeded random joint positions
(uniform within finite limits, else [-pi, pi]; keyed by joint name, so no joint order is
assumed) and, at each, `pin.framesForwardKinematics` with `data.oMf[f]` of every BODY frame
(one per URDF link, links attached by fixed joints included): the rotation row-major
(9 numbers) and the translation (3 numbers) of the link frame in the root link's frame.

The model is built with mimic=False (every moving joint its own coordinate, optctl's
`independent` mode). For a URDF with `<mimic>` joints, states with "coupled": true have each
mimic joint set to multiplier * q[source] + offset (scripts/pinocchio_ref.py `mimic_map`),
so that optctl's coupled model, given the independent joints only, must reproduce them.
"""

import json
import os
import sys

import numpy as np
import pinocchio as pin

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from pinocchio_ref import mimic_map, q_pin  # noqa: E402

ROBOTS = {
    "panda_arm": "fixtures/panda_arm.urdf",
    "ur5_robot": "fixtures/ur5_robot.urdf",
    "branched_mixed": "fixtures/urdf-extra/branched_mixed.urdf",
    "panda_corpus": "fixtures/corpus/panda.urdf",
}
STATES = 6


def sample_q(model, rng):
    q = np.zeros(model.nv)
    for i in range(1, model.njoints):
        j = model.joints[i]
        lo, hi = -np.pi, np.pi
        if j.nq == 1:
            a, b = model.lowerPositionLimit[j.idx_q], model.upperPositionLimit[j.idx_q]
            if np.isfinite(a) and np.isfinite(b) and abs(a) < 1e10 and b > a:
                lo, hi = a, b
        q[j.idx_v] = rng.uniform(lo, hi)
    return q


def placements(model, data, q):
    pin.framesForwardKinematics(model, data, q_pin(model, q))
    out = {}
    for f in range(model.nframes):
        fr = model.frames[f]
        if fr.type != pin.FrameType.BODY:
            continue
        m = data.oMf[f]
        out[fr.name] = [float(x) for x in m.rotation.reshape(-1)] + [
            float(x) for x in m.translation
        ]
    return out


def main():
    rng = np.random.default_rng(20261216)
    for name, path in ROBOTS.items():
        model = pin.buildModelFromUrdf(path, mimic=False)
        data = model.createData()
        names = [model.names[i] for i in range(1, model.njoints)]
        idx_v = [model.joints[i].idx_v for i in range(1, model.njoints)]
        mimics, _ = mimic_map(path)
        states = []
        for k in range(STATES + (2 if mimics else 0)):
            q = sample_q(model, rng)
            coupled = k >= STATES
            if coupled:
                by = dict(zip(names, idx_v))
                for m in mimics:
                    q[by[m["joint"]]] = m["multiplier"] * q[by[m["follows"]]] + m["offset"]
            state = {
                "coupled": coupled,
                "q": {n: float(q[v]) for n, v in zip(names, idx_v)},
                "links": placements(model, data, q),
            }
            states.append(state)
        doc = {"urdf": path, "pinocchio": pin.__version__, "states": states}
        out = f"fixtures/pinocchio/fk/{name}.json"
        with open(out, "w") as f:
            f.write("{\n " + f'"urdf": {json.dumps(path)},\n "pinocchio": {json.dumps(pin.__version__)},\n "states": [\n  ')
            f.write(",\n  ".join(json.dumps(s, separators=(",", ":")) for s in doc["states"]))
            f.write("\n ]\n}\n")
        print(out, len(states), "states,", len(states[0]["links"]), "links")


if __name__ == "__main__":
    main()
