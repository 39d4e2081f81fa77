#!/usr/bin/env python3
"""optctl against Pinocchio on every URDF of example-robot-data 6.0.0; writes docs/urdf-corpus.md.

Development tool only (no test or CI job runs Python). From the repository root:

    cargo build --release -p optctl
    /work/pinvenv/bin/python scripts/urdf_corpus.py              # pip download of the wheel
    /work/pinvenv/bin/python scripts/urdf_corpus.py --wheel example_robot_data-6.0.0-0-py3-none-any.whl

(any Python with `pin` 4.1.0 and numpy). For every URDF in the wheel it loads the file in
Pinocchio (mimic=False, and mimic=True where the file has mimic joints and Pinocchio accepts
it), runs `optctl dynamics URDF --states F --json` and `optctl regressor URDF --states F --json`
at seeded random states within the joint limits, matches joints (and the regressor's bodies)
by name and compares tau, M, C, G, Mdot, the standard regressor Y and the parameters theta:
error = max abs error / max abs value (absolute where the reference is zero), the worst over
the states and the quantities. Conventions as in scripts/gen_pinocchio_fixtures.py.

Modes:

- full: a robot without mimic joints (a `<mimic>` on a fixed joint is ignored), optctl's
  default, against the mimic=False model.
- independent (`--mimic independent`): every mimic joint its own coordinate, against the
  mimic=False model directly.
- coupled (`--mimic coupled`): the coordinates are the independent joints; the reference is
  P' X P of the mimic=False model at q = P q_r + offset (scripts/pinocchio_ref.py). Its tau, M
  and G are also compared with Pinocchio's mimic=True model where that loads (own column,
  tolerance 1e-12); Pinocchio 4.1's Coriolis matrix with mimic=True is wrong and not used. The
  `"mimic"` list of `optctl dynamics --json` is checked against the URDF's flattened map. A
  file whose mimic map is invalid (a mimic of a joint that does not exist) must be refused
  in this mode with exit code 2.

A binary without the `--mimic` flag (clap exits 2) is recorded as "mimic not supported by
this binary". States are given by name (`"joints": [...]` in the states file); a binary that
does not know that key gets them permuted into the order of its `--json` "joints". Files with
no moving joint must be refused with exit code 2.
"""

import argparse
import glob
import json
import os
import shlex
import subprocess
import sys
import tempfile
import zipfile

import numpy as np
import pinocchio as pin

from pinocchio_ref import (PARAM_ORDER, Coupling, MimicError, joint_names, mimic_map,
                           mimic_true_terms, sample, self_check, terms, urdf_joints)

VERSION = "6.0.0"
SEED = 20251101
TOL = 1e-9
TOL_MIMIC_TRUE = 1e-12
FLOOR = 1e-3
QUANTITIES = ["tau", "M", "C", "G", "Mdot", "Y", "theta"]


def fetch_wheel(tmp):
    cmd = [sys.executable, "-m", "pip", "download", "--no-deps", "--only-binary=:all:",
           "-d", tmp, f"example-robot-data=={VERSION}"]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    found = glob.glob(os.path.join(tmp, f"example_robot_data-{VERSION}-*.whl"))
    if not found:
        sys.exit(f"pip download left no example_robot_data-{VERSION} wheel in {tmp}")
    return found[0]


def rel_err(ours, ref, floor=0.0):
    """max |ours - ref| / max |ref|, the scale at least `floor` (absolute error where both
    are zero)."""
    ours, ref = np.asarray(ours, float), np.asarray(ref, float)
    if ours.shape != ref.shape:
        raise Mismatch(f"shape {ours.shape} vs Pinocchio's {ref.shape}")
    err = np.abs(ours - ref).max(initial=0.0)
    scale = max(np.abs(ref).max(initial=0.0), floor)
    return err / scale if scale > 0 else err


def velocity_floor(M, qd):
    """The scale floor of C and Mdot: FLOOR * max |M| * max |qd|. Both are zero in exact
    arithmetic on some robots (a rotor spinning about its own symmetry axis), where Pinocchio
    and optctl return different rounding noise (1e-20 against a natural size |M| |qd| of
    1e-4); against its natural size such a C is compared, not against its noise."""
    return FLOOR * np.abs(M).max(initial=0.0) * np.abs(qd).max(initial=0.0)


class Mismatch(Exception):
    pass


class Optctl:
    def __init__(self, exe, tmp, root):
        self.exe, self.tmp, self.root = exe, tmp, root
        self.count = 0

    def write_states(self, doc):
        self.count += 1
        path = os.path.join(self.tmp, f"states{self.count}.json")
        with open(path, "w") as f:
            json.dump(doc, f)
        return path

    def run(self, *args):
        p = subprocess.run([self.exe, *args], capture_output=True, text=True, timeout=600)
        return p.returncode, p.stdout, p.stderr.replace(self.root + os.sep, "")


def first_error(stderr):
    lines = [l for l in stderr.splitlines() if l.strip() and not l.startswith("warning:")]
    return lines[0].removeprefix("error: ") if lines else "(no message)"


def warnings_of(stderr):
    return [l[len("warning:"):].strip() for l in stderr.splitlines() if l.startswith("warning:")]


class Robot:
    """The Pinocchio side of one URDF file."""

    def __init__(self, path):
        self.path = path
        self.model = pin.buildModelFromUrdf(path)
        self.data = self.model.createData()
        bad = [self.model.names[i] for i in range(1, self.model.njoints)
               if self.model.joints[i].nv != 1]
        if bad:
            raise ValueError(f"joints with nv != 1 in Pinocchio: {bad}")
        self.names = joint_names(self.model)
        self.child = {n: j[2] for n, j in urdf_joints(path).items()}
        self.theta = np.array([x for i in range(1, self.model.njoints)
                               for x in self.model.inertias[i].toDynamicParameters()])
        self.mimic_error = None
        try:
            self.mimics, self.ignored = mimic_map(path)
        except MimicError as e:
            self.mimics, self.ignored, self.mimic_error = [], [], str(e)
            self.n_mimic_tags = sum(1 for j in urdf_joints(path).values()
                                    if j[3] is not None and j[0] != "fixed")
        self.coupling = Coupling(self.names, self.mimics)
        self.mimic_true = None
        self.mimic_true_error = None
        if self.mimics or self.mimic_error:
            try:
                self.mimic_true = pin.buildModelFromUrdf(path, mimic=True)
                self.mimic_true_data = self.mimic_true.createData()
            except Exception as e:  # noqa: BLE001 - Pinocchio raises plain exceptions
                self.mimic_true_error = str(e).strip().splitlines()[0]

    def states(self, nstates, seed):
        rng = np.random.default_rng(seed)
        return [sample(self.model, rng) for _ in range(nstates)]


def reference(robot, mode, nstates, seed):
    """The seeded states of a mode (in the order of its coordinates) and Pinocchio's terms at
    each: P' X P of the mimic=False model in coupled mode, plus the mimic=True model's tau, M,
    G where it loads; and Pinocchio's own consistency checks (`self_check`, and mimic=True
    against P' X P)."""
    coupled = mode == "coupled"
    cp = robot.coupling
    coords = cp.independent if coupled else robot.names
    idx = [robot.names.index(n) for n in coords]
    check = {"Mdot - (C + C')": 0.0, "Y theta - tau": 0.0}
    out = []
    for q, qd, qdd in robot.states(nstates, seed):
        q, qd, qdd = q[idx], qd[idx], qdd[idx]
        t = terms(robot.model, robot.data, *(cp.full_state(q, qd, qdd) if coupled else (q, qd, qdd)))
        for k, v in self_check(robot.model, t).items():
            check[k] = max(check[k], v)
        ref = cp.reduce(t) if coupled else t
        mt = None
        if coupled and robot.mimic_true is not None:
            mt = mimic_true_terms(robot.mimic_true, robot.mimic_true_data, coords, q, qd, qdd)
            e = max(rel_err(ref[k], mt[k]) for k in mt)
            check["mimic=True - P' X P"] = max(check.get("mimic=True - P' X P", 0.0), e)
        out.append({"q": q, "qd": qd, "qdd": qdd, "ref": ref, "mimic_true": mt})
    return coords, out, check


def compare_mode(robot, optctl, mode, nstates, seed):
    """One optctl mode against the reference: a dict with status, errors per quantity, the
    warnings and notes, and Pinocchio's own checks."""
    path = robot.path
    flag = [] if mode == "full" else ["--mimic", mode]
    coupled = mode == "coupled"
    coords, samples, pin_check = reference(robot, mode, nstates, seed)
    res = {"mode": mode, "errors": {}, "notes": [], "warnings": [], "pin_check": pin_check}

    empty = optctl.write_states({"samples": []})
    rc, out, err = optctl.run("dynamics", path, *flag, "--states", empty, "--json")
    res["warnings"] = warnings_of(err)
    if rc == 2 and "unexpected argument '--mimic'" in err:
        res["status"] = "mimic not supported by this binary"
        # What the binary does with the file in its only mode.
        rc0, _, err0 = optctl.run("dynamics", path, "--states", empty, "--json")
        res["warnings"] = warnings_of(err0)
        if rc0 != 0:
            res["message"] = f"exit {rc0}: {first_error(err0)}"
        return res
    expect_refusal = coupled and robot.mimic_error is not None
    if rc != 0:
        res["status"] = "refused"
        res["message"] = f"exit {rc}: {first_error(err)}"
        if expect_refusal:
            res["status"] = "refused as required" if rc == 2 else "refused, wrong exit code"
        return res
    if expect_refusal:
        res["status"] = "MISMATCH"
        res["message"] = f"loads although {robot.mimic_error}"
        return res
    doc = json.loads(out)
    order = doc["joints"]
    if sorted(order) != sorted(coords):
        res["status"] = "MISMATCH"
        res["message"] = (f"coordinates {sorted(set(order) ^ set(coords))} differ "
                          f"({len(order)} in optctl, {len(coords)} expected)")
        return res
    if coupled:
        want = {m["joint"]: (m["follows"], m["multiplier"], m["offset"]) for m in robot.mimics}
        if "mimic" not in doc:
            res["notes"].append('no "mimic" key in `dynamics --json`')
        else:
            ours = {m["joint"]: (m["follows"], m["multiplier"], m["offset"]) for m in doc["mimic"]}
            if ours.keys() != want.keys() or any(
                    ours[k][0] != want[k][0] or abs(ours[k][1] - want[k][1]) > 1e-15
                    or abs(ours[k][2] - want[k][2]) > 1e-15 for k in want):
                res["status"] = "MISMATCH"
                res["message"] = (f'"mimic" of `dynamics --json` is {doc["mimic"]}, '
                                  f"the URDF gives {robot.mimics}")
                return res

    # The states by name; permuted into optctl's order if it does not read "joints".
    def states_doc(names):
        perm = [coords.index(n) for n in names]
        return {"samples": [{k: list(map(float, np.asarray(s[k])[perm])) for k in ("q", "qd", "qdd")}
                            for s in samples]}

    states = optctl.write_states({"joints": coords, **states_doc(coords)})
    rc, out, err = optctl.run("dynamics", path, *flag, "--states", states, "--json")
    if rc == 2 and 'unknown key "joints"' in err:
        res["notes"].append("states permuted into optctl's order (no `joints` key in states files)")
        states = optctl.write_states(states_doc(order))
        rc, out, err = optctl.run("dynamics", path, *flag, "--states", states, "--json")
    if rc != 0:
        res["status"] = "refused"
        res["message"] = f"dynamics exit {rc}: {first_error(err)}"
        return res
    dyn = json.loads(out)
    rc, out, err = optctl.run("regressor", path, *flag, "--states", states, "--json")
    if rc != 0:
        res["status"] = "refused"
        res["message"] = f"regressor exit {rc}: {first_error(err)}"
        return res
    reg = json.loads(out)

    # ours[perm] is in the reference order (coords); the regressor's columns by body name.
    perm = [dyn["joints"].index(n) for n in coords]
    rperm = [reg["joints"].index(n) for n in coords]
    bodies = reg["bodies"]
    cols = []
    for n in robot.names:
        b = robot.child[n]
        if b not in bodies:
            res["status"] = "MISMATCH"
            res["message"] = f"regressor has no body '{b}' (child of joint '{n}')"
            return res
        k = bodies.index(b)
        cols += [10 * k + p for p in range(10)]
        names = reg["param_names"][10 * k:10 * k + 10]
        if names != [f"{b}.{p}" for p in PARAM_ORDER]:
            raise Mismatch(f"parameter names of body {b}: {names}")
    if len(reg["params"]) != len(cols):
        res["status"] = "MISMATCH"
        res["message"] = f"{len(reg['params'])} parameters, Pinocchio has {len(cols)}"
        return res

    worst = {q: 0.0 for q in QUANTITIES}
    worst_mt = {q: 0.0 for q in ("tau", "M", "G")} if coupled and robot.mimic_true else None
    worst["theta"] = rel_err(np.asarray(reg["params"])[cols], robot.theta)
    ix = np.ix_(perm, perm)
    for s, smp in enumerate(samples):
        ref, d = smp["ref"], dyn["samples"][s]
        ours = {"tau": np.asarray(d["tau"])[perm], "G": np.asarray(d["G"])[perm],
                "M": np.asarray(d["M"])[ix], "C": np.asarray(d["C"])[ix],
                "Mdot": np.asarray(d["Mdot"])[ix]}
        floor = velocity_floor(ref["M"], smp["qd"])
        for k, v in ours.items():
            worst[k] = max(worst[k], rel_err(v, ref[k], floor if k in ("C", "Mdot") else 0.0))
        y = np.asarray(reg["samples"][s]["Y"])
        worst["Y"] = max(worst["Y"], rel_err(y[np.ix_(rperm, cols)], ref["regressor"]))
        if worst_mt is not None:
            for k in worst_mt:
                worst_mt[k] = max(worst_mt[k], rel_err(ours[k], smp["mimic_true"][k]))
    res["errors"] = worst
    res["mimic_true"] = worst_mt
    res["status"] = "match" if max(worst.values()) <= TOL else "MISMATCH"
    return res


def compare_file(path, rel, optctl, nstates):
    row = {"file": rel, "modes": [], "warnings": []}
    seed = SEED + sum(map(ord, rel))
    try:
        robot = Robot(path)
    except Exception as e:  # noqa: BLE001 - Pinocchio's parser raises RuntimeError, ValueError, ...
        row["pinocchio"] = str(e).strip().splitlines()[0]
        empty = optctl.write_states({"samples": []})
        rc, _, err = optctl.run("dynamics", path, "--states", empty, "--json")
        row["warnings"] = warnings_of(err)
        row["status"] = ("Pinocchio refuses it; optctl too (exit 2: "
                         f"{first_error(err)})" if rc == 2 else
                         f"Pinocchio refuses it; optctl exit {rc}")
        return row
    row["robot"] = robot
    row["dof"] = (len(robot.coupling.independent), len(robot.names))
    if not robot.names:
        empty = optctl.write_states({"samples": []})
        rc, _, err = optctl.run("dynamics", path, "--states", empty, "--json")
        row["warnings"] = warnings_of(err)
        msg = first_error(err)
        row["zero_dof"] = True
        row["status"] = (f"0 DoF, refused as required (exit 2: {msg})" if rc == 2 else
                         f"0 DoF, NOT refused with exit 2 (exit {rc}: {msg})")
        row["ok"] = rc == 2
        return row
    modes = ["independent", "coupled"] if robot.mimics or robot.mimic_error else ["full"]
    for mode in modes:
        try:
            r = compare_mode(robot, optctl, mode, nstates, seed)
        except (Mismatch, KeyError, ValueError, IndexError) as e:
            r = {"mode": mode, "status": "MISMATCH", "message": f"{type(e).__name__}: {e}",
                 "errors": {}, "notes": [], "warnings": []}
        row["modes"].append(r)
    row["warnings"] = row["modes"][0]["warnings"]
    ok = all(m["status"] in ("match", "refused as required") for m in row["modes"])
    row["ok"] = ok
    row["status"] = summarize(row["modes"])
    return row


def summarize(modes):
    if len(modes) > 1 and all(m["status"] == "mimic not supported by this binary" for m in modes):
        msg = modes[0].get("message")
        return "mimic not supported by this binary" + (f" (without the flag: {msg})" if msg else "")
    parts = []
    for m in modes:
        tag = "" if m["mode"] == "full" else f'{m["mode"]}: '
        s = m["status"]
        if s in ("match", "refused as required") and not m.get("message"):
            parts.append(f"{tag}{s}")
        elif s == "refused as required":
            parts.append(f"{tag}{s} ({m['message']})")
        elif s == "MISMATCH" and not m.get("message"):
            bad = [f"{k} {v:.1e}" for k, v in m["errors"].items() if v > TOL]
            parts.append(f"{tag}**MISMATCH** ({', '.join(bad)})")
        else:
            extra = f" ({m['message']})" if m.get("message") else ""
            s = "**MISMATCH**" if s == "MISMATCH" else s
            parts.append(f"{tag}{s}{extra}")
    return "; ".join(parts)


def fmt_err(m):
    if m is None:
        return "—"
    if not m.get("errors"):
        return {"refused": "refused", "refused as required": "refused ✓",
                "mimic not supported by this binary": "n/a"}.get(m["status"], "—")
    k, v = max(m["errors"].items(), key=lambda kv: kv[1])
    return f"{v:.1e} ({k})"


def md_cell(s):
    return str(s).replace("|", "\\|").replace("\n", " ")


def write_markdown(rows, out, command, optctl_version, optctl_path, commit, nstates):
    loadable = [r for r in rows if "robot" in r]
    moving = [r for r in loadable if not r.get("zero_dof")]
    zero = [r for r in loadable if r.get("zero_dof")]
    n_match = sum(1 for r in moving if r["ok"])
    n_zero_ok = sum(1 for r in zero if r.get("ok"))
    lines = [
        "# optctl on the example-robot-data corpus, compared with Pinocchio",
        "",
        "Generated by `scripts/urdf_corpus.py` (do not edit by hand):",
        "",
        f"    {command}",
        "",
        f"- example-robot-data {VERSION} (PyPI wheel; BSD-2-Clause, per-robot licenses inside), "
        f"{len(rows)} URDF files, {len(loadable)} of them parsed by Pinocchio.",
        f"- Reference: Pinocchio (`pin`) {pin.__version__}, fixed base, gravity "
        f"{list(map(float, pin.Model().gravity.linear))}; optctl: `{optctl_version}` "
        f"(`{optctl_path}`), repository at commit {commit}.",
        f"- {nstates} seeded random states per file and mode (q uniform within the joint "
        "limits, else [-pi, pi]; qd, qdd uniform in [-2, 2]); joints, bodies and parameters "
        "matched by name.",
        "- Error: max abs error / max abs value over tau, M, C, G, Mdot, the standard regressor "
        "Y and the parameters theta, the worst of all states and quantities (the quantity in "
        f"brackets). **match**: every error <= {TOL:g}. For C and Mdot the max abs value is "
        f"taken as at least {FLOOR:g} max|M| max|qd|: on a rotor spinning about its symmetry "
        "axis (iris) both are zero in exact arithmetic and the two libraries return different "
        "rounding noise (1e-20).",
        "- Modes: *full* (no mimic joint) and *independent* (`--mimic independent`) against "
        "Pinocchio's mimic=False model; *coupled* (`--mimic coupled`) against P' X P of it at "
        "q = P q_r + offset (tau_r = P' tau, M_r = P' M P, C_r = P' C P, Mdot_r = P' Mdot P, "
        "G_r = P' G, Y_r = P' Y). The *mimic=True* column compares coupled tau, M, G with "
        f"Pinocchio's mimic=True model (tolerance {TOL_MIMIC_TRUE:g}) where that model loads; "
        "Pinocchio 4.1's Coriolis matrix with mimic=True is wrong and not used.",
        "- DoF: the model's coordinates (coupled mode) / its moving joints.",
        "",
        f"**{n_match} of {len(moving)}** files with a moving joint match in every mode; "
        f"{n_zero_ok} of {len(zero)} files with no moving joint are refused with exit code 2; "
        f"{n_match + n_zero_ok} of the {len(loadable)} files Pinocchio parses are as required.",
        "",
        "| robot file | DoF | mimic joints | warnings | full / independent | coupled "
        "| coupled vs mimic=True | status |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        robot = r.get("robot")
        dof = "—" if robot is None else f"{r['dof'][0]} / {r['dof'][1]}"
        if robot is None:
            mim = "—"
        elif robot.mimic_error:
            mim = f"{robot.n_mimic_tags} (invalid: {robot.mimic_error})"
        else:
            mim = str(len(robot.mimics)) if robot.mimics else "0"
            if robot.ignored:
                mim += f" (+{len(robot.ignored)} on fixed joints)"
        by_mode = {m["mode"]: m for m in r["modes"]}
        first = by_mode.get("full") or by_mode.get("independent")
        coupled = by_mode.get("coupled")
        if coupled is None:
            mt = "—"
        elif coupled.get("mimic_true"):
            v = max(coupled["mimic_true"].values())
            mt = f"{v:.1e}" + ("" if v <= TOL_MIMIC_TRUE else " **> 1e-12**")
        elif robot.mimic_true_error:
            mt = "Pinocchio refuses mimic=True"
        else:
            mt = "n/a"
        lines.append("| " + " | ".join(md_cell(c) for c in [
            r["file"], dof, mim, len(r["warnings"]), fmt_err(first), fmt_err(coupled), mt,
            r["status"]]) + " |")
    notes = sorted({n for r in rows for m in r["modes"] for n in m["notes"]})
    if notes:
        lines += ["", "Notes on this binary:", ""] + [f"- {n}" for n in notes]
    lines += ["", "## Pinocchio's own consistency", "",
              "Worst over the states of each file: |Mdot - (C + C')| and |Y theta - tau| "
              "(relative to max(1, max abs value)) of the mimic=False model, and its P' X P "
              "against the mimic=True model's tau, M, G (relative).", ""]
    pc = {}
    for r in rows:
        for m in r["modes"]:
            for k, v in (m.get("pin_check") or {}).items():
                pc[k] = max(pc.get(k, 0.0), v)
    lines += [f"- {k}: {v:.1e}" for k, v in pc.items()] or ["- (no file compared)"]
    warned = [r for r in rows if r["warnings"]]
    if warned:
        lines += ["", "## Warnings", "", "As printed by optctl on stderr (first mode).", ""]
        for r in warned:
            lines.append(f"- {r['file']} ({len(r['warnings'])}):")
            for w in r["warnings"][:12]:
                lines.append(f"  - {md_cell(w)}")
            if len(r["warnings"]) > 12:
                lines.append(f"  - ... and {len(r['warnings']) - 12} more")
    with open(out, "w") as f:
        f.write("\n".join(lines) + "\n")
    return n_match, len(moving), n_zero_ok, len(zero)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--wheel", help=f"example_robot_data-{VERSION} wheel (default: pip download)")
    ap.add_argument("--optctl", default="target/release/optctl", help="the optctl binary")
    ap.add_argument("--out", default="docs/urdf-corpus.md")
    ap.add_argument("--states", type=int, default=4, help="random states per file and mode")
    ap.add_argument("--only", help="only files whose path contains this string")
    args = ap.parse_args()
    if args.states < 4:
        sys.exit("--states: at least 4")
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    os.chdir(root)
    exe = os.path.abspath(args.optctl)
    if not os.path.isfile(exe):
        sys.exit(f"{args.optctl}: no such binary (cargo build --release -p optctl)")
    version = subprocess.run([exe, "--version"], capture_output=True, text=True).stdout.strip()
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True,
                            text=True).stdout.strip() or "unknown"
    if subprocess.run(["git", "status", "--porcelain", "--untracked-files=no", "--", "crates"],
                      capture_output=True, text=True).stdout.strip():
        commit += " (with uncommitted changes in crates/)"
    newest = max((os.path.getmtime(os.path.join(d, f)) for d, _, fs in os.walk("crates")
                  for f in fs if f == "Cargo.toml" or (f.endswith(".rs") and "/src" in d)),
                 default=0.0)
    if newest > os.path.getmtime(exe):
        print(f"warning: {args.optctl} is older than the sources in crates/", file=sys.stderr)
    shown = ["/work/pinvenv/bin/python" if sys.executable.startswith("/work/pinvenv") else "python3",
             "scripts/urdf_corpus.py"] + sys.argv[1:]
    command = " ".join(shlex.quote(a) for a in shown)
    with tempfile.TemporaryDirectory(prefix="urdf-corpus-") as tmp:
        wheel = args.wheel or fetch_wheel(tmp)
        unpacked = os.path.join(tmp, "wheel")
        with zipfile.ZipFile(wheel) as z:
            z.extractall(unpacked)
        base = os.path.join(unpacked, "cmeel.prefix", "share", "example-robot-data", "robots")
        files = sorted(glob.glob(os.path.join(base, "**", "*.urdf"), recursive=True))
        if args.only:
            files = [f for f in files if args.only in f]
        optctl = Optctl(exe, tmp, base)
        rows = []
        for f in files:
            rel = os.path.relpath(f, base)
            row = compare_file(f, rel, optctl, args.states)
            print(f"{rel}: {row['status']}", flush=True)
            rows.append(row)
    n_match, n_moving, n_zero_ok, n_zero = write_markdown(rows, args.out, command, version,
                                                          args.optctl, commit, args.states)
    print(f"{args.out}: {n_match} of {n_moving} files with a moving joint match; "
          f"{n_zero_ok} of {n_zero} 0-DoF files refused with exit 2")


if __name__ == "__main__":
    main()
