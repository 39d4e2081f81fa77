"""Pinocchio reference computations shared by the fixture generators and the corpus comparison.

Development tool only (no test or CI job runs Python). Imported by
scripts/gen_pinocchio_fixtures.py, scripts/gen_corpus_fixtures.py and scripts/urdf_corpus.py;
the conventions (joint order, continuous joints, Mdot, symmetrized M, regressor columns) are
documented in scripts/gen_pinocchio_fixtures.py.

Mimic joints. `mimic_map` reads the `<mimic>` elements of a URDF (q_m = multiplier * q_s +
offset, defaults 1 and 0) on the moving joints, ignores those on fixed joints and flattens
chains (q_a = m1 q_b + o1, q_b = m2 q_c + o2 gives q_a = m1 m2 q_c + m1 o2 + o1). `Coupling`
is the constant map from the independent joints (the model's coordinates in coupled mode) to
all joints: q = P q_r + offset, qd = P qd_r, qdd = P qdd_r; the reduced terms are
tau_r = P' tau, M_r = P' M P, C_r = P' C P, Mdot_r = P' Mdot P, G_r = P' G and Y_r = P' Y,
all from Pinocchio's mimic=False model (its 4.1 Coriolis matrix with mimic=True is wrong and
its regressors refuse mimic models).
"""

import json
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin

# Per body, the order of Pinocchio's Inertia.toDynamicParameters() and of optctl's theta.
PARAM_ORDER = ["m", "mcx", "mcy", "mcz", "Ixx", "Ixy", "Iyy", "Ixz", "Iyz", "Izz"]
MOVING = ("revolute", "continuous", "prismatic")


def q_pin(model, q):
    """Joint angles (one per coordinate, indexed by idx_v) to Pinocchio's configuration vector.

    A continuous joint becomes (cos q, sin q) (nq = 2); a mimic joint (nq = 0 in a mimic=True
    model) has no entry of its own.
    """
    out = np.zeros(model.nq)
    for i in range(1, model.njoints):
        j = model.joints[i]
        if j.nq == 0:
            continue
        x = q[j.idx_v]
        if j.nq == 2:
            out[j.idx_q:j.idx_q + 2] = [np.cos(x), np.sin(x)]
        else:
            out[j.idx_q] = x
    return out


def sample(model, rng):
    """A random state: q uniform within finite joint limits (else [-pi, pi]), qd and qdd
    uniform in [-2, 2]."""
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
    """Mdot = sum_k dM/dq_k qd_k from computeRNEADerivatives: column j is
    (dtau/dq(q, 0, e_j) - dtau/dq(q, 0, 0)) qd, since tau(q, 0, a) = M(q) a + G(q)."""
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


def terms(model, data, q, qd, qdd):
    """tau, M (symmetrized), C, G, Mdot and the regressor Y of a mimic=False model at one state
    (q, qd, qdd one entry per joint, in Pinocchio's order)."""
    qp = q_pin(model, q)
    tau = pin.rnea(model, data, qp, qd, qdd).copy()
    M = pin.crba(model, data, qp).copy()
    M = np.triu(M) + np.triu(M, 1).T
    C = pin.computeCoriolisMatrix(model, data, qp, qd).copy()
    G = pin.computeGeneralizedGravity(model, data, qp).copy()
    Y = pin.computeJointTorqueRegressor(model, data, qp, qd, qdd).copy()
    Md = mdot(model, data, qp, qd)
    return {"tau": tau, "M": M, "C": C, "G": G, "Mdot": Md, "regressor": Y}


def self_check(model, t):
    """Pinocchio's own consistency at one state: |Mdot - (C + C')| and |Y theta - tau|, each
    relative to max(1, max abs value)."""
    theta = np.concatenate([model.inertias[i].toDynamicParameters()
                            for i in range(1, model.njoints)])
    md, C, tau = t["Mdot"], t["C"], t["tau"]
    return {
        "Mdot - (C + C')": np.abs(md - C - C.T).max(initial=0.0) / max(1.0, np.abs(md).max(initial=0.0)),
        "Y theta - tau": np.abs(t["regressor"] @ theta - tau).max(initial=0.0)
        / max(1.0, np.abs(tau).max(initial=0.0)),
    }


def joint_names(model):
    """Names of the joints with a coordinate of their own, in Pinocchio's order (idx_v)."""
    named = [(model.joints[i].idx_v, model.names[i]) for i in range(1, model.njoints)
             if model.joints[i].nv > 0]
    return [n for _, n in sorted(named)]


class MimicError(ValueError):
    pass


def urdf_joints(path):
    """name -> (type, parent link, child link, mimic element or None), from the URDF XML."""
    root = ET.parse(path).getroot()
    out = {}
    for j in root.findall("joint"):
        parent, child = j.find("parent"), j.find("child")
        out[j.get("name")] = (j.get("type"), parent.get("link") if parent is not None else None,
                              child.get("link") if child is not None else None, j.find("mimic"))
    return out


def mimic_map(path):
    """The flattened mimic map of the moving joints of a URDF, in document order:
    [{"joint", "follows", "multiplier", "offset"}], and the names of the fixed joints whose
    `<mimic>` is ignored. Raises MimicError for a mimic of a missing or fixed joint, a joint
    that mimics itself, or a cycle."""
    joints = urdf_joints(path)
    direct = {}
    ignored = []
    for name, (kind, _, _, m) in joints.items():
        if m is None:
            continue
        if kind not in MOVING:
            ignored.append(name)
            continue
        src = m.get("joint")
        if src == name:
            raise MimicError(f"joint '{name}' mimics itself")
        if src not in joints:
            raise MimicError(f"joint '{name}' mimics '{src}', which does not exist")
        if joints[src][0] not in MOVING:
            raise MimicError(f"joint '{name}' mimics '{src}', which is {joints[src][0]}")
        direct[name] = (src, float(m.get("multiplier", "1")), float(m.get("offset", "0")))
    out = []
    for name in direct:
        src, mult, off = direct[name]
        seen = [name]
        while src in direct:
            if src in seen:
                raise MimicError("mimic cycle: " + " -> ".join(seen + [src]))
            seen.append(src)
            s2, m2, o2 = direct[src]
            src, mult, off = s2, mult * m2, mult * o2 + off
        out.append({"joint": name, "follows": src, "multiplier": mult, "offset": off})
    return out, ignored


class Coupling:
    """q = P q_r + offset from the independent joints (`independent`, in the order of `names`
    without the mimic joints) to all joints (`names`)."""

    def __init__(self, names, mimics):
        follow = {m["joint"]: m for m in mimics}
        self.names = list(names)
        self.independent = [n for n in names if n not in follow]
        col = {n: k for k, n in enumerate(self.independent)}
        self.P = np.zeros((len(names), len(self.independent)))
        self.offset = np.zeros(len(names))
        for i, n in enumerate(names):
            if n in follow:
                m = follow[n]
                self.P[i, col[m["follows"]]] = m["multiplier"]
                self.offset[i] = m["offset"]
            else:
                self.P[i, col[n]] = 1.0

    def full_state(self, q_r, qd_r, qdd_r):
        P = self.P
        return P @ q_r + self.offset, P @ qd_r, P @ qdd_r

    def reduce(self, t):
        """The reduced terms P' X (P) of the full-coordinate terms `t` (see `terms`)."""
        P = self.P
        return {
            "tau": P.T @ t["tau"], "G": P.T @ t["G"], "regressor": P.T @ t["regressor"],
            "M": P.T @ t["M"] @ P, "C": P.T @ t["C"] @ P, "Mdot": P.T @ t["Mdot"] @ P,
        }


def mimic_true_terms(model, data, names_r, q_r, qd_r, qdd_r):
    """tau, M (symmetrized) and G of a mimic=True model at a reduced state given in the order
    `names_r` (mapped by name onto the model's coordinates); results in the order `names_r`."""
    own = joint_names(model)
    if sorted(own) != sorted(names_r):
        raise ValueError(f"mimic=True coordinates {own} are not the independent joints {names_r}")
    perm = [names_r.index(n) for n in own]  # own[k] is names_r[perm[k]]
    qp = q_pin(model, np.asarray(q_r)[perm])
    tau = pin.rnea(model, data, qp, np.asarray(qd_r)[perm], np.asarray(qdd_r)[perm]).copy()
    M = pin.crba(model, data, qp).copy()
    M = np.triu(M) + np.triu(M, 1).T
    G = pin.computeGeneralizedGravity(model, data, qp).copy()
    inv = np.argsort(perm)  # back to names_r order
    return {"tau": tau[inv], "M": M[np.ix_(inv, inv)], "G": G[inv]}


def record(arrays):
    """JSON-ready lists (vectors) and lists of rows (matrices) of a dict of numpy arrays,
    in the key order given; floats round-trip (json writes repr)."""
    return {k: rows(v) if np.ndim(v) == 2 else list(map(float, v)) for k, v in arrays.items()}


def dump(doc, out):
    """Writes `doc` with one line per key and per state (its "states" list): diffable, and far
    smaller than indented numbers."""
    doc = dict(doc)
    states_json = ",\n  ".join(json.dumps(s, separators=(",", ":")) for s in doc.pop("states"))
    head = ",\n ".join(f"{json.dumps(k)}: {json.dumps(v)}" for k, v in doc.items())
    with open(out, "w") as f:
        f.write("{\n " + head + ',\n "states": [\n  ' + states_json + "\n ]\n}\n")
