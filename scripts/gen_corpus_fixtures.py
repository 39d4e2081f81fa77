#!/usr/bin/env python3
"""Pinocchio reference JSON for the corpus fixtures (crates/optctl-dyn/tests/corpus.rs).

Development tool only (no test or CI job runs Python). From the repository root:

    /work/pinvenv/bin/python scripts/gen_corpus_fixtures.py              # JSON from fixtures/corpus/*.urdf
    /work/pinvenv/bin/python scripts/gen_corpus_fixtures.py --copy [--wheel PATH]

`--copy` first copies the URDF files (text only, no meshes) of example-robot-data 6.0.0 (the
wheel at PATH, else `pip download`) into fixtures/corpus/ and each robot's license files into
fixtures/licenses/<package>.README.md / .LICENSE. Then, for each robot, it writes
fixtures/pinocchio/corpus/<robot>.json with Pinocchio's mimic=False model at NSTATES seeded
random states:

    joint_names   all moving joints, Pinocchio's order (depth-first, children sorted by name)
    bodies        the child link of each joint (the regressor's 10 columns per body)
    params        per body [m, mcx, mcy, mcz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz]
    mimic         the URDF's flattened mimic map [{"joint", "follows", "multiplier", "offset"}]
                  (moving joints; `mimic_ignored`: fixed joints whose <mimic> is ignored)
    states        q, qd, qdd (one per joint) and tau, M, C, G, Mdot, regressor in full
                  coordinates; for a robot with mimic joints the state is coupled:
                  q = P q_r + offset, qd = P qd_r, qdd = P qdd_r (q_r of the independent joints
                  sampled within their limits), and, where Pinocchio loads the file with
                  mimic=True, `mimic_true` holds its tau, M, G in the order of
                  `independent_joints` (its Coriolis matrix with mimic=True is wrong: not kept).

Conventions (continuous joints, Mdot, symmetrized M, regressor columns) as in
scripts/gen_pinocchio_fixtures.py; the computations are scripts/pinocchio_ref.py.
"""

import argparse
import os
import shutil
import sys
import tempfile
import zipfile

import numpy as np
import pinocchio as pin

from pinocchio_ref import (Coupling, dump, joint_names, mimic_map, mimic_true_terms, record,
                           sample, self_check, terms, urdf_joints)
from urdf_corpus import VERSION, fetch_wheel

# robot -> (path in the wheel under robots/, what the file stands for)
ROBOTS = {
    "panda": ("panda_description/urdf/panda.urdf",
              "arm with gripper: panda_finger_joint2 mimics panda_finger_joint1"),
    "talos_left_arm": ("talos_data/robots/talos_left_arm.urdf",
                       "six <mimic> elements on fixed joints (nothing to mimic)"),
    "tiago_no_hand": ("tiago_description/robots/tiago_no_hand.urdf",
                      "positive semidefinite inertia: arm_tool_link, 0.1 kg with a zero tensor"),
    "so101": ("so_arm_description/urdf/so101.urdf",
              "gripper_frame_link: 1e-9 kg with a zero tensor"),
    "allegro_right_hand": ("allegro_hand_description/urdf/allegro_right_hand.urdf",
                           "principal moments that violate the triangle inequality (CAD export)"),
    "icub_reduced": ("icub_description/robots/icub_reduced.urdf",
                     "<texture/> without a filename; zero inertia tensors"),
    "romeo": ("romeo_description/urdf/romeo.urdf",
              "22 finger joints mimic LHand / RHand; Pinocchio 4.1 refuses it with mimic=True"),
    "kinova": ("kinova_description/robots/kinova.urdf",
               "continuous joints (Pinocchio's cos/sin); loads today"),
}
NSTATES = 4
SEED = 20251102


def copy_from_wheel(wheel):
    with tempfile.TemporaryDirectory(prefix="corpus-fixtures-") as tmp:
        wheel = wheel or fetch_wheel(tmp)
        with zipfile.ZipFile(wheel) as z:
            z.extractall(os.path.join(tmp, "x"))
        base = os.path.join(tmp, "x", "cmeel.prefix", "share", "example-robot-data", "robots")
        os.makedirs("fixtures/corpus", exist_ok=True)
        licenses = []
        for robot, (rel, why) in ROBOTS.items():
            shutil.copyfile(os.path.join(base, rel), f"fixtures/corpus/{robot}.urdf")
            package = rel.split("/")[0]
            files = []
            for name, suffix in (("README.md", "README.md"), ("LICENSE", "LICENSE")):
                src = os.path.join(base, package, name)
                if os.path.isfile(src):
                    shutil.copyfile(src, f"fixtures/licenses/{package}.{suffix}")
                    files.append(f"{package}.{suffix}")
            stated = ""
            readme = os.path.join(base, package, "README.md")
            if os.path.isfile(readme):
                for line in open(readme):
                    if line.lower().startswith("license:"):
                        stated = line.split(":", 1)[1].strip()
            header = file_license_note(os.path.join(base, rel))
            licenses.append((robot, rel, why, stated, header, files))
    write_readme(licenses)


def file_license_note(path):
    """The license a URDF file states in its own header comment, if any."""
    text = open(path, encoding="utf-8").read(4000)
    for marker in ("Creative Commons Attribution-NonCommercial-NoDerivs 3.0",):
        if marker in text:
            return marker
    return ""


def write_readme(licenses):
    lines = [
        "# Corpus fixtures",
        "",
        f"URDF files (text only; the meshes they name are not copied) from example-robot-data "
        f"{VERSION} (PyPI wheel, `cmeel.prefix/share/example-robot-data/robots/`), copied "
        "unmodified by `scripts/gen_corpus_fixtures.py --copy`. The package is BSD-2-Clause "
        "(../licenses/example-robot-data.LICENSE, \"unless otherwise stated in individual "
        "files\"); each robot's own license is stated in its package README, copied to "
        "../licenses/ with the package's LICENSE file where the wheel has one.",
        "",
        "Pinocchio reference values: ../pinocchio/corpus/<robot>.json "
        "(`scripts/gen_corpus_fixtures.py`), compared in crates/optctl-dyn/tests/corpus.rs.",
        "",
        "| fixture | source path in the wheel | stands for | license | license files |",
        "|---|---|---|---|---|",
    ]
    for robot, rel, why, stated, header, files in licenses:
        lic = stated or "see the package README"
        if header:
            lic += f"; the file's own header: {header} Unported (verbatim copy)"
        lines.append(f"| {robot}.urdf | robots/{rel} | {why} | {lic} | "
                     + ", ".join(f"../licenses/{f}" for f in files) + " |")
    if any(h for *_, h, _ in licenses):
        lines += ["", "The talos and tiago files carry a Creative Commons "
                  "Attribution-NonCommercial-NoDerivs 3.0 header (Copyright PAL Robotics, S.L.) "
                  "although their package README says Apache-2.0; they are kept verbatim, "
                  "with that header, as test data only."]
    with open("fixtures/corpus/README.md", "w") as f:
        f.write("\n".join(lines) + "\n")


def generate(robot, rel):
    path = f"fixtures/corpus/{robot}.urdf"
    model = pin.buildModelFromUrdf(path)
    data = model.createData()
    names = joint_names(model)
    child = {n: j[2] for n, j in urdf_joints(path).items()}
    mimics, ignored = mimic_map(path)
    cp = Coupling(names, mimics)
    idx = [names.index(n) for n in cp.independent]
    mt_model, mt_error = None, None
    if mimics:
        try:
            mt_model = pin.buildModelFromUrdf(path, mimic=True)
            mt_data = mt_model.createData()
        except Exception as e:  # noqa: BLE001 - Pinocchio raises plain exceptions
            mt_error = str(e).strip().splitlines()[0]
    rng = np.random.default_rng(SEED + sum(map(ord, robot)))
    worst = {"Y theta - tau": 0.0, "Mdot - (C + C')": 0.0}
    if mt_model is not None:
        worst["mimic_true - P' X P"] = 0.0
    states = []
    for _ in range(NSTATES):
        q, qd, qdd = sample(model, rng)
        qr, qdr, qddr = q[idx], qd[idx], qdd[idx]
        q, qd, qdd = cp.full_state(qr, qdr, qddr)
        t = terms(model, data, q, qd, qdd)
        for k, v in self_check(model, t).items():
            worst[k] = max(worst[k], v)
        st = record({"q": q, "qd": qd, "qdd": qdd, **t})
        if mt_model is not None:
            mt = mimic_true_terms(mt_model, mt_data, cp.independent, qr, qdr, qddr)
            red = cp.reduce(t)
            for k in mt:
                e = np.abs(mt[k] - red[k]).max() / np.abs(mt[k]).max()
                worst["mimic_true - P' X P"] = max(worst["mimic_true - P' X P"], e)
            st["mimic_true"] = record(mt)
        states.append(st)
    for k, v in worst.items():
        if v > 1e-10:
            sys.exit(f"{robot}: Pinocchio self-check failed: {k} = {v:e}")
    doc = {
        "robot": robot,
        "urdf": path,
        "source": f"example-robot-data {VERSION}: robots/{rel}",
        "pinocchio_version": pin.__version__,
        "generator": "scripts/gen_corpus_fixtures.py",
        "seed": SEED,
        "gravity": list(map(float, model.gravity.linear)),
        "joint_names": names,
        "joint_order": "Pinocchio's: depth-first, children of a link sorted by joint name",
        "bodies": [child[n] for n in names],
        "param_order": "per body [m, mcx, mcy, mcz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz], "
                       "inertia about the joint frame origin, in the joint frame",
        "params": [list(map(float, model.inertias[i].toDynamicParameters()))
                   for i in range(1, model.njoints)],
        "mimic": mimics,
        "mimic_ignored": ignored,
        "independent_joints": cp.independent,
        "mimic_true": ("loaded" if mt_model is not None else
                       f"refused: {mt_error}" if mt_error else "no mimic joint"),
        "self_check": worst,
        "states": states,
    }
    out = f"fixtures/pinocchio/corpus/{robot}.json"
    dump(doc, out)
    print(f"{out}: {len(names)} joints, {len(cp.independent)} independent, "
          f"{os.path.getsize(out)} bytes, self-check {worst}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--copy", action="store_true",
                    help="first copy the URDF and license files from the wheel")
    ap.add_argument("--wheel", help=f"example_robot_data-{VERSION} wheel (default: pip download)")
    args = ap.parse_args()
    os.chdir(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    if args.copy:
        copy_from_wheel(args.wheel)
    os.makedirs("fixtures/pinocchio/corpus", exist_ok=True)
    for robot, (rel, _) in ROBOTS.items():
        generate(robot, rel)


if __name__ == "__main__":
    main()
