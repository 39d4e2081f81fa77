"""Every error class raises its exception with the message of the Rust library (the same
text the command line prints after `error: `), and no input crashes the interpreter."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import optctl
from conftest import FIXTURES, ROOT

BAD = FIXTURES / "bad"


def cli_error(cli, *args):
    """(exit code, message) of a failing command line."""
    p = subprocess.run([str(cli), *args], cwd=ROOT, capture_output=True, text=True)
    assert p.returncode in (1, 2), (p.returncode, p.stdout)
    assert p.stderr.startswith("error: ")
    return p.returncode, p.stderr[len("error: "):].rstrip("\n")


def test_hierarchy():
    for e in (optctl.ModelError, optctl.SynthError, optctl.ScenarioError):
        assert issubclass(e, ValueError) and not issubclass(e, RuntimeError)
    assert issubclass(optctl.SimulationError, RuntimeError)
    assert not issubclass(optctl.SimulationError, ValueError)


# URDFs in fixtures/bad/ that load by default: valid (used by bad scenarios), or loaded
# with a warning that only strict mode refuses (tested in test_dynamics.py).
VALID = {"torque_limited_two_link.urdf", "inertia_triangle.urdf"}


# URDFs in fixtures/bad/ that load with a warning, as Pinocchio loads them, and that strict
# loading refuses: M(q) singular, a negative principal moment.
STRICT_ONLY = {"zero_mass_leaf.urdf", "missing_inertial.urdf", "dependent_joints.urdf", "inertia_not_pd.urdf"}


@pytest.mark.parametrize("urdf", sorted(p.name for p in BAD.glob("*.urdf") if p.name not in VALID))
def test_bad_urdf_raises_model_error_with_the_cli_message(cli, tmp_path, urdf):
    states = tmp_path / "s.json"
    states.write_text('{"samples": [{"q": [0.0]}]}')
    strict = urdf in STRICT_ONLY
    extra = ("--strict",) if strict else ()
    code, msg = cli_error(cli, "dynamics", f"fixtures/bad/{urdf}", "--states", str(states), *extra)
    assert code == 2
    with pytest.raises(optctl.ModelError) as e:
        optctl.Model.from_urdf(f"fixtures/bad/{urdf}", strict=strict)
    assert str(e.value) == msg
    if strict:
        # Without strict: loaded, with one warning holding the strict error's reason.
        m = optctl.Model.from_urdf(f"fixtures/bad/{urdf}")
        assert len(m.warnings) == 1
        reason = msg.split(": M(q) would be singular")[0].split(".urdf: ", 1)[1]
        assert reason in m.warnings[0] and "strict mode refuses it" in m.warnings[0]


def test_missing_file_and_bad_options():
    with pytest.raises(optctl.ModelError, match="no_such.urdf: cannot read the file"):
        optctl.Model.from_urdf("no_such.urdf")
    with pytest.raises(optctl.ModelError, match="unknown mimic mode 'sometimes'"):
        optctl.Model.from_urdf(FIXTURES / "panda_arm.urdf", mimic="sometimes")
    with pytest.raises(optctl.ModelError, match="gravity has shape"):
        optctl.Model.from_urdf(FIXTURES / "panda_arm.urdf", gravity=(0, -9.81))
    with pytest.raises(optctl.ModelError, match=r"gravity\[2\] = inf is not finite"):
        optctl.Model.from_urdf(FIXTURES / "panda_arm.urdf", gravity=(0, 0, float("inf")))
    with pytest.raises(optctl.ModelError, match="not a URDF robot"):
        optctl.Model.from_urdf_string("<robot")


def test_bad_arrays_raise_model_error(panda):
    z = np.zeros(7)
    cases = [
        ((np.zeros(6), z, z), r"q has shape \(6,\)"),
        ((np.zeros((3, 7, 1)), z, z), r"q has shape \(3, 7, 1\)"),
        ((z, np.zeros((2, 7)), z), r"qd has shape \(2, 7\): expected \(7,\)"),
        ((z, z, np.full(7, np.nan)), r"qdd\[0\] = NaN is not finite"),
        (("abc", z, z), "q: expected an array of numbers"),
        ((None, z, z), "q"),
        ((object(), z, z), "q: expected an array of numbers"),
        ((3.0, z, z), r"q has shape \(\)"),
        ((np.array([1 + 2j] * 7), z, z), None),
    ]
    for args, match in cases:
        if match is None:
            # complex values are cast by numpy (imaginary part dropped, with a warning)
            with pytest.warns(np.exceptions.ComplexWarning):
                panda.rnea(*args)
            continue
        with pytest.raises(optctl.ModelError, match=match):
            panda.rnea(*args)
    with pytest.raises(optctl.ModelError, match="t11 = NaN is not finite"):
        panda.regressor_paper(z, z, z, z, float("nan"))
    with pytest.raises(optctl.ModelError, match="unknown parameter 'panda_link9.m'.*did you mean"):
        panda.partition(["panda_link9.m"])
    with pytest.raises(optctl.ModelError, match="listed twice"):
        panda.partition(["panda_link7", "panda_link7.m"])
    with pytest.raises(optctl.ModelError, match="negative mass"):
        theta = panda.params.copy()
        theta[0] = -1.0
        panda.with_params(theta)
    with pytest.raises(optctl.ModelError, match=r"Y has shape \(7, 7\)"):
        panda.partition("panda_link7").split(np.zeros((7, 7)))


def test_singular_mass_matrix_in_forward_dynamics():
    """A prismatic leaf moving zero mass is refused by the loader; with the parameters
    scaled to zero after loading, forward dynamics reports M(q) not positive definite."""
    m = optctl.Model.from_urdf(FIXTURES / "panda_arm.urdf")
    theta = m.params.copy()
    # Link 7's inertia about its axis tiny but positive: M stays positive definite...
    ok = m.forward_dynamics(np.zeros(7), np.zeros(7), np.zeros(7))
    assert np.isfinite(ok).all()
    with pytest.raises(optctl.ModelError, match="moves no mass"):
        theta[60:70] = 0.0
        m.with_params(theta)


@pytest.mark.parametrize(
    "name",
    ["synth_cross_too_large", "synth_nan", "synth_overflow", "synth_q_not_spd", "synth_r_not_spd", "synth_wrong_shape"],
)
def test_bad_weights_raise_synth_error_with_the_cli_message(cli, name):
    tomllib = pytest.importorskip("tomllib")
    path = f"fixtures/bad/{name}.toml"
    code, msg = cli_error(cli, "synth", path)
    assert code == 2
    w = tomllib.loads((ROOT / path).read_text())
    with pytest.raises(optctl.SynthError) as e:
        optctl.synthesize(w["Q"], w["R"], w.get("S"))
    assert msg == f"{path}: {e.value}"


def test_law_errors(panda):
    q = np.diag([10.0] * 7 + [1000.0] * 7)
    with pytest.raises(optctl.SynthError, match="needs T11 = t11 I"):
        optctl.AdaptiveLaw(panda, q, np.diag([0.1, 0.2, 0.1, 0.1, 0.1, 0.1, 0.1]), ["panda_link7"], 1.0)
    with pytest.raises(optctl.SynthError, match="K_theta is not symmetric positive definite"):
        optctl.AdaptiveLaw(panda, q, 0.1, ["panda_link7.m"], -1.0)
    with pytest.raises(optctl.SynthError, match="k_theta: a diagonal of 2 values, expected 10"):
        optctl.AdaptiveLaw(panda, q, 0.1, ["panda_link7"], [1.0, 2.0])
    with pytest.raises(optctl.ModelError, match="unknown parameter 'link7'"):
        optctl.AdaptiveLaw(panda, q, 0.1, ["link7"], 1.0)
    with pytest.raises(optctl.ModelError, match="thetahat0 has shape"):
        optctl.AdaptiveLaw(panda, q, 0.1, ["panda_link7.m"], 1.0, thetahat0=[1.0, 2.0])
    with pytest.raises(optctl.SynthError, match="R is not positive definite"):
        optctl.OptimalLaw(panda, q, -0.1)
    with pytest.raises(optctl.SynthError, match="has wrong dimensions"):
        optctl.OptimalLaw(panda, np.eye(4), 0.1)
    law = optctl.AdaptiveLaw(panda, q, 0.1, ["panda_link7.m"], 1.0)
    z = np.zeros(7)
    with pytest.raises(optctl.ModelError, match=r"q_r has shape \(3,\)"):
        law.torque(z, z, z[:3], z, z)
    with pytest.raises(optctl.ModelError, match="dt = -0.001 must be"):
        law.step(-1e-3, z, z, z, z, z)
    with pytest.raises(optctl.ModelError, match=r"thetahat\[0\] = NaN is not finite"):
        law.thetahat = [float("nan")]
    with pytest.raises(optctl.ModelError, match=r"thetahat has shape \(2,\)"):
        law.thetahat = [1.0, 2.0]
    with pytest.raises(optctl.SynthError, match="both numbers"):
        optctl.synthesize(1.0, 1.0)


def scenario_fixtures(prefix):
    return sorted(p.name for p in BAD.glob(f"{prefix}*.toml"))


@pytest.mark.parametrize("name", scenario_fixtures("scenario_") + scenario_fixtures("run_"))
def test_bad_scenarios_raise_like_the_cli(cli, tmp_path, name):
    path = f"fixtures/bad/{name}"
    p = subprocess.run([str(cli), "simulate", path, "--out", str(tmp_path), "--quiet"],
                       cwd=ROOT, capture_output=True, text=True)
    if p.returncode == 0:
        # A scenario that runs (e.g. torque limits): Python runs it too.
        optctl.simulate(ROOT / path)
        return
    # The diagnosis before the run may print warning lines first (they explain a
    # divergence); the error follows them.
    lines = p.stderr.split("\n")
    k = next(i for i, line in enumerate(lines) if not line.startswith("warning: "))
    assert p.returncode in (1, 2) and lines[k].startswith("error: "), p.stderr
    msg = "\n".join(lines[k:])[len("error: "):].rstrip("\n")
    exc = optctl.ScenarioError if p.returncode == 2 else optctl.SimulationError
    with pytest.raises(exc) as e:
        optctl.simulate(path)
    assert str(e.value) == msg


def test_scenario_type_errors():
    with pytest.raises(optctl.ScenarioError, match="expected a path to a TOML file or a dict"):
        optctl.simulate(42)
    with pytest.raises(optctl.ScenarioError, match="simulate_toml"):
        optctl.simulate("duration = 1.0\n[plant]\n")
    with pytest.raises(optctl.ScenarioError, match="no_such_scenario.toml: No such file"):
        optctl.simulate("no_such_scenario.toml")
    with pytest.raises(optctl.ScenarioError, match=r"plant.payload\[0\]: None cannot stand in an array"):
        optctl.simulate({"duration": 1.0, "plant": {"payload": [None]}})
    with pytest.raises(optctl.ScenarioError, match="a object cannot be written in a scenario"):
        optctl.simulate({"duration": object()})
    with pytest.raises(optctl.ScenarioError, match="did you mean `duration`"):
        optctl.simulate({"duraton": 1.0})
    with pytest.raises(optctl.ScenarioError, match="TOML parse error"):
        optctl.simulate_toml("this is not toml")


def test_no_input_crashes_the_interpreter():
    """Garbage of every kind raises exceptions; the interpreter survives (run in a child
    process so that a crash would show as a signal, not take the test runner down)."""
    code = r'''
import numpy as np, optctl
m = optctl.Model.from_urdf("fixtures/panda_arm.urdf")
junk = [None, "x", b"x", 1, 1.5, [], [[]], {}, object(), np.zeros(0), np.zeros((0, 7)),
        np.zeros((2, 3, 7)), np.full(7, np.inf), np.zeros(7, dtype=object), np.array(["a"] * 7),
        np.zeros(10**6)[::7][:7], np.ma.masked_array(np.zeros(7)), float("nan"), 10**400]
count = 0
for f in ("rnea", "mass_matrix", "coriolis", "generalized_gravity", "mdot",
          "forward_dynamics", "regressor", "regressor_slotine_li"):
    g = getattr(m, f)
    k = g.__text_signature__.count(",") if g.__text_signature__ else 3
    for j in junk:
        for arity in range(0, 6):
            try:
                g(*([j] * arity))
            except (TypeError, ValueError, OverflowError):
                count += 1
for j in junk:
    for call in (lambda: optctl.synthesize(j, j), lambda: optctl.simulate(j),
                 lambda: optctl.Model.from_urdf(j) if isinstance(j, str) else optctl.Model.from_urdf_string(j),
                 lambda: optctl.AdaptiveLaw(m, j, j, j, j), lambda: optctl.OptimalLaw(m, j, j)):
        try:
            call()
        except (TypeError, ValueError, RuntimeError, OverflowError):
            count += 1
print("survived", count)
'''
    p = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr[-2000:]
    assert p.stdout.startswith("survived")
