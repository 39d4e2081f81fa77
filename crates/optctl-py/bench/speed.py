"""Speed of the Python package against Pinocchio's Python bindings and against the Rust
side alone, in one run on the same machine (a benchmark, not a test: it prints numbers
and the targets they are held to).

    python crates/optctl-py/bench/speed.py [--json FILE] [--quick]

Measured on the Franka Panda (fixtures/panda_arm.urdf), random states within the joint
limits (fixed seed):

- one call from Python: ``Model.rnea`` (and the other methods) against ``pin.rnea``
  (``crba``, ``computeCoriolisMatrix``, ``computeGeneralizedGravity``,
  ``computeJointTorqueRegressor``, ``aba``) of Pinocchio 4.1: batches of calls, the
  functions interleaved batch by batch; reported the fastest batch's mean time per call
  (``timeit``'s advice: the least disturbed by other jobs on a shared machine, and what
  the targets are judged on) and the median over batches beside it;
- a batch of 10,000 states on one thread (``set_num_threads(1)``) against a Rust loop
  over the same states (``optctl._optctl._rust_loop_seconds``: the same kernel, one workspace, no
  Python), and on two threads;
- ``AdaptiveLaw.step`` from Python (all ten parameters of panda_link7 unknown) against
  the same step on the Rust side alone.

Targets: rnea <= 0.6x Pinocchio; batch on one thread <= 1.3x the Rust per-state time,
faster on two; AdaptiveLaw.step <= 2 us.
"""

from __future__ import annotations

import argparse
import json
import pathlib
import statistics
import sys
import time

import numpy as np

import optctl

ROOT = pathlib.Path(__file__).resolve().parents[3]
URDF = ROOT / "fixtures" / "panda_arm.urdf"


def per_call(f, calls: int) -> float:
    """Mean seconds per call of f over `calls` calls."""
    t0 = time.perf_counter()
    for _ in range(calls):
        f()
    return (time.perf_counter() - t0) / calls


def interleaved(fs: dict, calls: int, batches: int) -> tuple[dict, dict]:
    """(fastest, median) over batches of the mean time per call, the functions'
    batches interleaved (so that slow phases of a shared machine hit all of them alike)."""
    for f in fs.values():
        per_call(f, calls)  # warm-up
    times = {k: [] for k in fs}
    for _ in range(batches):
        for k, f in fs.items():
            times[k].append(per_call(f, calls))
    return ({k: min(v) for k, v in times.items()}, {k: statistics.median(v) for k, v in times.items()})


def states(model: optctl.Model, count: int, seed: int = 7):
    rng = np.random.default_rng(seed)
    lim = model.limits
    q = rng.uniform(lim["lower"], lim["upper"], size=(count, model.dof))
    qd = rng.uniform(-2, 2, size=(count, model.dof))
    qdd = rng.uniform(-2, 2, size=(count, model.dof))
    return q, qd, qdd


def single_calls(model, quick: bool) -> dict:
    q, qd, qdd = states(model, 1)
    q, qd, qdd = q[0], qd[0], qdd[0]
    ours = {
        "rnea": lambda: model.rnea(q, qd, qdd),
        "mass_matrix": lambda: model.mass_matrix(q),
        "coriolis": lambda: model.coriolis(q, qd),
        "generalized_gravity": lambda: model.generalized_gravity(q),
        "forward_dynamics": lambda: model.forward_dynamics(q, qd, qdd),
        "regressor": lambda: model.regressor(q, qd, qdd),
    }
    fs = {f"optctl.{k}": f for k, f in ours.items()}
    try:
        import pinocchio as pin

        pm = pin.buildModelFromUrdf(str(URDF))
        pd = pm.createData()
        assert [pm.names[i] for i in range(1, pm.njoints)] == model.joint_names
        assert np.allclose(pin.rnea(pm, pd, q, qd, qdd), model.rnea(q, qd, qdd), rtol=1e-12, atol=1e-12)
        fs.update({
            "pin.rnea": lambda: pin.rnea(pm, pd, q, qd, qdd),
            "pin.crba": lambda: pin.crba(pm, pd, q),
            "pin.computeCoriolisMatrix": lambda: pin.computeCoriolisMatrix(pm, pd, q, qd),
            "pin.computeGeneralizedGravity": lambda: pin.computeGeneralizedGravity(pm, pd, q),
            "pin.aba": lambda: pin.aba(pm, pd, q, qd, qdd),
            "pin.computeJointTorqueRegressor": lambda: pin.computeJointTorqueRegressor(pm, pd, q, qd, qdd),
        })
        version = pin.__version__
    except ImportError:
        version = None
    calls, batches = (2000, 15) if quick else (5000, 61)
    best, med = interleaved(fs, calls, batches)
    return {
        "pinocchio": version,
        "us_per_call": {k: v * 1e6 for k, v in best.items()},
        "us_per_call_median": {k: v * 1e6 for k, v in med.items()},
    }


def batches(model, quick: bool) -> dict:
    count = 10_000
    q, qd, qdd = states(model, count, seed=11)
    reps = 5 if quick else 21
    out = {}
    for method, args in [("rnea", (q, qd, qdd)), ("mass_matrix", (q,)), ("regressor", (q, qd, qdd))]:
        f = getattr(model, method)
        times = {"rust": [], 1: [], 2: []}
        for _ in range(reps):  # the three interleaved, the fastest of each kept
            times["rust"].append(optctl._optctl._rust_loop_seconds(model, method, list(args), repeat=1))
            for threads in (1, 2):
                optctl.set_num_threads(threads)
                times[threads].append(per_call(lambda: f(*args), 1))
        optctl.set_num_threads(None)
        res = {"rust_loop_us_per_state": min(times["rust"]) / count * 1e6}
        for threads in (1, 2):
            res[f"threads_{threads}_us_per_state"] = min(times[threads]) / count * 1e6
        res["ratio_1_thread_to_rust"] = res["threads_1_us_per_state"] / res["rust_loop_us_per_state"]
        res["speedup_2_threads"] = res["threads_1_us_per_state"] / res["threads_2_us_per_state"]
        out[method] = res
    return out


def adaptive_step(model, quick: bool) -> dict:
    law = optctl.AdaptiveLaw(model, np.diag([10.0] * 7 + [1000.0] * 7), 0.1,
                             unknown=["panda_link7"], k_theta=1.0)
    q, qd, qdd = states(model, 2, seed=3)
    x = [q[0], qd[0], q[1], qd[1], qdd[1]]
    saved = law.thetahat.copy()
    calls, nb = (2000, 15) if quick else (5000, 41)
    best, med = interleaved({"step": lambda: law.step(1e-3, *x), "torque": lambda: law.torque(*x)}, calls, nb)
    law.thetahat = saved
    rust = optctl._optctl._rust_law_step_seconds(law, [v.tolist() for v in x], count=calls, repeat=nb)
    return {
        "python_step_us": best["step"] * 1e6,
        "python_step_us_median": med["step"] * 1e6,
        "python_torque_us": best["torque"] * 1e6,
        "rust_step_us": rust * 1e6,
    }


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description="optctl Python speed benchmark")
    ap.add_argument("--json", type=pathlib.Path, help="also write the numbers here")
    ap.add_argument("--quick", action="store_true", help="fewer repetitions")
    args = ap.parse_args(argv)
    model = optctl.Model.from_urdf(URDF)
    res = {
        "optctl": optctl.__version__,
        "python": sys.version.split()[0],
        "numpy": np.__version__,
        "cores": optctl.get_num_threads(),
        "single": single_calls(model, args.quick),
        "batch_10000": batches(model, args.quick),
        "adaptive_step": adaptive_step(model, args.quick),
    }
    s = res["single"]["us_per_call"]
    sm = res["single"]["us_per_call_median"]
    print(f"Panda, Python {res['python']}, numpy {res['numpy']}, Pinocchio {res['single']['pinocchio']}")
    print("one call from Python [us], fastest batch (median over batches):")
    pairs = [("rnea", "pin.rnea"), ("mass_matrix", "pin.crba"), ("coriolis", "pin.computeCoriolisMatrix"),
             ("generalized_gravity", "pin.computeGeneralizedGravity"), ("forward_dynamics", "pin.aba"),
             ("regressor", "pin.computeJointTorqueRegressor")]
    for ours, theirs in pairs:
        a, am = s[f"optctl.{ours}"], sm[f"optctl.{ours}"]
        b, bm = s.get(theirs, float("nan")), sm.get(theirs, float("nan"))
        print(f"  {ours:20s} {a:6.3f} ({am:6.3f})   {theirs:31s} {b:6.3f} ({bm:6.3f})"
              f"   ratio {a / b:4.2f} ({am / bm:4.2f})")
    if "pin.rnea" in s:
        r = s["optctl.rnea"] / s["pin.rnea"]
        print(f"  rnea ratio {r:.2f} (target <= 0.6): {'met' if r <= 0.6 else 'NOT met'}")
    print("batch of 10,000 states [us per state]:")
    for m, b in res["batch_10000"].items():
        print(f"  {m:12s} rust loop {b['rust_loop_us_per_state']:.3f}  1 thread {b['threads_1_us_per_state']:.3f}"
              f" ({b['ratio_1_thread_to_rust']:.2f}x, target <= 1.3)  2 threads {b['threads_2_us_per_state']:.3f}"
              f" ({b['speedup_2_threads']:.2f}x faster)")
    a = res["adaptive_step"]
    print(f"AdaptiveLaw.step: Python {a['python_step_us']:.3f} us ({a['python_step_us_median']:.3f}; target <= 2),"
          f" torque {a['python_torque_us']:.3f} us, Rust alone {a['rust_step_us']:.3f} us")
    if args.json:
        args.json.write_text(json.dumps(res, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
