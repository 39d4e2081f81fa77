"""The self-optimizing adaptive law of Johansson (1990), eqs (48)-(49), from
``optctl.AdaptiveLaw`` driving the Franka Panda in MuJoCo, beside the same scenario run by
``optctl.simulate``.

The plant is MuJoCo's model of ``fixtures/panda_arm.urdf`` carrying a payload the law does
not know (2 kg at 20 cm along the flange axis of ``panda_link7``). So that MuJoCo
simulates eq (1), ``M(q) qdd + C(q, qd) qd + G(q) = tau``, and nothing else: visuals and
collision meshes are dropped, ``<dynamics>`` (damping, friction) removed, armature,
damping, friction loss and stiffness set to zero, and joint limits and contacts
disabled. MuJoCo integrates with RK4 at 0.1 ms; the law runs at 1 kHz with a zero-order
hold (``AdaptiveLaw.step``: the torque held over the sample, thetahat advanced by explicit
Euler). ``optctl.simulate`` runs the same scenario in sampled-data mode
(``integrator.control_rate = 1000``, RK4 at 0.1 ms), and the two joint trajectories are
compared sample by sample.

Measured over 10 s (``--duration 10``): max |q_MuJoCo - q_optctl| = 7.9e-14 rad with
optctl's RK4 at 0.1 ms, 1.7e-14 rad with its Dormand-Prince 5(4) at rtol 1e-11; the
estimates agree to 1.3e-12. The two programs integrate the same eq (1) under the same held
torques, so what remains is floating-point rounding of two independent implementations
(MuJoCo's recursive dynamics in its own frames, optctl's RNEA / CRBA; numpy's and Rust's
sine in the reference), which the stable closed loop carries along without growth; RK4's
truncation error at 0.1 ms (of order h^4) is below it. The payload is lumped by MuJoCo
into panda_link7 exactly as optctl lumps a point mass, and its zero rotational inertia is
accepted by both.

    python examples/python/mujoco_adaptive.py [--duration 10] [--plot FILE | --no-plot]
        [--integrator rk4|dopri5]

Needs ``mujoco`` (PyPI) and, for the figure, ``matplotlib``.
"""

from __future__ import annotations

import argparse
import pathlib
import sys
import xml.etree.ElementTree as ET

import mujoco
import numpy as np

import optctl

ROOT = pathlib.Path(__file__).resolve().parents[2]
URDF = ROOT / "fixtures" / "panda_arm.urdf"

# The payload of the plant, a point mass in the joint frame of panda_link7.
PAYLOAD = {"body": "panda_link7", "mass": 2.0, "com": [0.0, 0.0, 0.2]}
# Q11 = 10 I, Q22 = 1000 I, R = 0.1 I: T11 = I (t11 = 1), T12 = 10 I, K = 100 I.
Q_DIAG = [10.0] * 7 + [1000.0] * 7
R = 0.1
# All ten parameters of panda_link7 adapted; K_theta scaled to their units.
UNKNOWN = ["panda_link7"]
K_THETA = [0.5, 5.0, 5.0, 5.0, 50.0, 50.0, 50.0, 50.0, 50.0, 50.0]
# q_r(t) = offset + amplitude sin(2 pi f t) per joint; q(0) = offset, qd(0) = 0.
OFFSET = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
AMPLITUDE = [0.4, 0.3, 0.4, 0.3, 0.5, 0.4, 0.5]
FREQ_HZ = [0.25, 0.2, 0.3, 0.25, 0.35, 0.3, 0.4]
CONTROL_DT = 1e-3
MUJOCO_DT = 1e-4


def reference(t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """q_r, qd_r, qdd_r of the sine reference at time t."""
    w = 2.0 * np.pi * np.asarray(FREQ_HZ)
    a = np.asarray(AMPLITUDE)
    s, c = np.sin(w * t), np.cos(w * t)
    return np.asarray(OFFSET) + a * s, a * w * c, -a * w * w * s


def urdf_for_mujoco(urdf: pathlib.Path, payload: dict | None) -> str:
    """The URDF without visuals, collisions and <dynamics>, with the payload as a link
    fixed to its body (MuJoCo lumps it into that body)."""
    robot = ET.parse(urdf).getroot()
    for link in robot.findall("link"):
        for tag in ("visual", "collision"):
            for e in link.findall(tag):
                link.remove(e)
    for joint in robot.findall("joint"):
        for e in joint.findall("dynamics"):
            joint.remove(e)
    if payload is not None:
        link = ET.SubElement(robot, "link", name="payload")
        inertial = ET.SubElement(link, "inertial")
        ET.SubElement(inertial, "origin", xyz=" ".join(map(str, payload["com"])), rpy="0 0 0")
        ET.SubElement(inertial, "mass", value=str(payload["mass"]))
        # A point mass: no rotational inertia of its own.
        ET.SubElement(inertial, "inertia", ixx="0", ixy="0", ixz="0", iyy="0", iyz="0", izz="0")
        joint = ET.SubElement(robot, "joint", name="payload_joint", type="fixed")
        ET.SubElement(joint, "parent", link=payload["body"])
        ET.SubElement(joint, "child", link="payload")
        ET.SubElement(joint, "origin", xyz="0 0 0", rpy="0 0 0")
    return ET.tostring(robot, encoding="unicode")


def mujoco_plant(urdf: pathlib.Path, payload: dict | None) -> mujoco.MjModel:
    """MuJoCo's model of the URDF as the plant of eq (1): RK4 at MUJOCO_DT, no damping,
    armature, friction loss, stiffness, joint limits or contacts."""
    m = mujoco.MjModel.from_xml_string(urdf_for_mujoco(urdf, payload))
    m.opt.timestep = MUJOCO_DT
    m.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    m.opt.disableflags |= (
        mujoco.mjtDisableBit.mjDSBL_CONTACT
        | mujoco.mjtDisableBit.mjDSBL_LIMIT
        | mujoco.mjtDisableBit.mjDSBL_FRICTIONLOSS
    )
    m.jnt_limited[:] = 0
    m.jnt_stiffness[:] = 0.0
    m.dof_damping[:] = 0.0
    m.dof_armature[:] = 0.0
    m.dof_frictionloss[:] = 0.0
    return m


def scenario(duration: float, integrator: str = "rk4") -> dict:
    """The same loop as an optctl scenario (docs/scenario.md), sampled-data mode:
    RK4 at MUJOCO_DT (as MuJoCo), or Dormand-Prince 5(4) at tight tolerances."""
    method = (
        {"method": "rk4", "h": MUJOCO_DT}
        if integrator == "rk4"
        else {"method": "dopri5", "rtol": 1e-11, "atol": 1e-13}
    )
    return {
        "name": "panda-mujoco-adaptive",
        "duration": duration,
        "log_rate": 1.0 / CONTROL_DT,
        "plant": {"model": "urdf", "urdf": str(URDF), "payload": [PAYLOAD]},
        "controller": {
            "law": "adaptive",
            "unknown": UNKNOWN,
            "k_theta": K_THETA,
            # the model without the payload (it inherits every plant key it does not give)
            "model": {"model": "urdf", "urdf": str(URDF), "payload": []},
        },
        "weights": {"Q": Q_DIAG, "R": R},
        "reference": {
            "type": "sine",
            "offset": OFFSET,
            "amplitude": AMPLITUDE,
            "freq_hz": FREQ_HZ,
        },
        "initial": {"q": OFFSET, "qd": [0.0] * 7},
        "integrator": {**method, "control_rate": 1.0 / CONTROL_DT},
    }


def run_mujoco(duration: float) -> dict:
    """The adaptive law at 1 kHz (zero-order hold) on the MuJoCo plant."""
    model = optctl.Model.from_urdf(URDF)  # the law's model: no payload
    law = optctl.AdaptiveLaw(
        model, np.diag(Q_DIAG), R, unknown=UNKNOWN, k_theta=K_THETA
    )
    m = mujoco_plant(URDF, PAYLOAD)
    d = mujoco.MjData(m)
    # MuJoCo's coordinates of optctl's joints, by name.
    qadr = np.array([m.joint(j).qposadr[0] for j in model.joint_names])
    vadr = np.array([m.joint(j).dofadr[0] for j in model.joint_names])
    d.qpos[qadr] = OFFSET
    d.qvel[vadr] = 0.0
    mujoco.mj_forward(m, d)
    steps = int(round(duration / CONTROL_DT))
    substeps = int(round(CONTROL_DT / MUJOCO_DT))
    t = np.arange(steps + 1) * CONTROL_DT
    q = np.empty((steps + 1, 7))
    q_r = np.empty((steps + 1, 7))
    tau = np.empty((steps + 1, 7))
    thetahat = np.empty((steps + 1, len(law.thetahat)))
    for k in range(steps + 1):
        qk, qdk = d.qpos[qadr].copy(), d.qvel[vadr].copy()
        ref = reference(t[k])
        q[k], q_r[k], thetahat[k] = qk, ref[0], law.thetahat
        tau[k] = law.step(CONTROL_DT, qk, qdk, *ref)
        if k == steps:
            break
        d.qfrc_applied[vadr] = tau[k]
        mujoco.mj_step(m, d, nstep=substeps)
    return {"t": t, "q": q, "q_r": q_r, "tau": tau, "thetahat": thetahat,
            "theta_names": law.unknown, "theta_true": true_parameters(model)}


def true_parameters(model: optctl.Model) -> np.ndarray:
    """The plant's values of the adapted parameters: panda_link7 with the payload."""
    theta = model.params
    k = model.body_names.index(PAYLOAD["body"])
    m, c = PAYLOAD["mass"], np.asarray(PAYLOAD["com"])
    # A point mass at c adds [m, m c, m (|c|^2 I - c c')] in the parameter layout.
    inertia = m * (c @ c * np.eye(3) - np.outer(c, c))
    add = [m, *(m * c), inertia[0, 0], inertia[0, 1], inertia[1, 1], inertia[0, 2],
           inertia[1, 2], inertia[2, 2]]
    return theta[10 * k:10 * k + 10] + np.asarray(add)


def run(duration: float = 10.0, integrator: str = "rk4") -> dict:
    """Both runs and their difference: ``max_dq`` [rad] is the largest
    |q_mujoco - q_optctl| over all joints and samples."""
    mj = run_mujoco(duration)
    sim = optctl.simulate(scenario(duration, integrator))
    dq = np.abs(mj["q"] - sim["q"])
    dtheta = np.abs(mj["thetahat"] - sim["thetahat"])
    return {
        "mujoco": mj,
        "optctl": sim,
        "max_dq": float(dq.max()),
        "max_dthetahat": float(dtheta.max()),
        "rms_tracking_error": float(np.sqrt(np.mean(np.sum((mj["q"] - mj["q_r"]) ** 2, axis=1)))),
    }


def plot(result: dict, path: pathlib.Path) -> None:
    """Tracking error q - q_r and thetahat of the MuJoCo run, and the difference of the
    two runs."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    mj, sim = result["mujoco"], result["optctl"]
    fig, ax = plt.subplots(3, 1, figsize=(9, 10), sharex=True)
    for j in range(7):
        ax[0].plot(mj["t"], mj["q"][:, j] - mj["q_r"][:, j], label=f"joint {j + 1}")
    ax[0].set_ylabel("q - q_r [rad]")
    ax[0].set_title("MuJoCo plant, optctl.AdaptiveLaw at 1 kHz (tracking error)")
    ax[0].legend(ncol=4, fontsize=8)
    for k, name in enumerate(mj["theta_names"]):
        line = ax[1].plot(mj["t"], mj["thetahat"][:, k], label=name.split(".")[1])
        ax[1].axhline(mj["theta_true"][k], color=line[0].get_color(), ls=":", lw=0.8)
    ax[1].set_ylabel("thetahat (dotted: plant)")
    ax[1].legend(ncol=5, fontsize=8)
    ax[2].semilogy(mj["t"], np.abs(mj["q"] - sim["q"]).max(axis=1) + 1e-18)
    ax[2].set_ylabel("max |q_MuJoCo - q_optctl| [rad]")
    ax[2].set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--duration", type=float, default=10.0, help="simulated time [s]")
    ap.add_argument("--plot", type=pathlib.Path, default=pathlib.Path("mujoco_adaptive.png"))
    ap.add_argument("--no-plot", action="store_true")
    ap.add_argument("--integrator", choices=["rk4", "dopri5"], default="rk4",
                    help="optctl.simulate's integrator (rk4: MuJoCo's step)")
    args = ap.parse_args(argv)
    r = run(args.duration, args.integrator)
    print(f"duration {args.duration} s, law at {1 / CONTROL_DT:.0f} Hz, MuJoCo RK4 at {MUJOCO_DT} s,"
          f" optctl.simulate {args.integrator}")
    print(f"rms |q - q_r| (MuJoCo)        {r['rms_tracking_error']:.3e} rad")
    print(f"max |q_MuJoCo - q_optctl|     {r['max_dq']:.3e} rad")
    print(f"max |thetahat difference|     {r['max_dthetahat']:.3e}")
    print("thetahat(end) vs plant:")
    mj = r["mujoco"]
    for name, a, b in zip(mj["theta_names"], mj["thetahat"][-1], mj["theta_true"]):
        print(f"  {name:18s} {a: .5f}  {b: .5f}")
    if not args.no_plot:
        try:
            plot(r, args.plot)
            print(f"wrote {args.plot}")
        except ImportError:
            print("matplotlib is not installed: no figure", file=sys.stderr)
    return 0 if r["max_dq"] <= 1e-4 else 1


if __name__ == "__main__":
    sys.exit(main())
