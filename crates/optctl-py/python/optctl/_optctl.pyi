"""Type stubs of the extension module ``optctl._optctl`` (re-exported by ``optctl``).

Equation numbers are those of R. Johansson, "Quadratic Optimization of Motion
Coordination and Control", IEEE Trans. Automatic Control 35(11), 1990.
"""

from __future__ import annotations

from typing import Any, Dict, List, Optional, Sequence, Tuple, Union, final

from typing_extensions import disjoint_base

from ._types import (
    ArrayLike,
    FloatArray,
    IntArray,
    Limits,
    MimicJoint,
    PathLike,
    SimResult,
    Weight,
)

__version__: str
__all__ = [
    "__version__",
    "ModelError",
    "SynthError",
    "ScenarioError",
    "SimulationError",
    "Model",
    "Partition",
    "Design",
    "Law",
    "OptimalLaw",
    "AdaptiveLaw",
    "synthesize",
    "simulate",
    "simulate_toml",
    "set_num_threads",
    "get_num_threads",
    "_rust_loop_seconds",
    "_rust_law_step_seconds",
]

class ModelError(ValueError):
    """A URDF that is not a rigid-body model, or bad input to a model method or a law
    (array shape, non-finite values, unknown parameter names, M(q) not positive
    definite)."""

class SynthError(ValueError):
    """Weights that admit no design of Theorem 1 / eqs (29)-(32), a K_theta that is not
    symmetric positive definite, or an adaptive law on a design with T11 != t11 I."""

class ScenarioError(ValueError):
    """A scenario that cannot be run (``optctl simulate`` exits 2)."""

class SimulationError(RuntimeError):
    """A closed-loop run that failed: divergence, step-size underflow, step budget
    (``optctl simulate`` exits 1)."""

@final
class Model:
    """A rigid-body model loaded from a URDF (fixed base; revolute, continuous, prismatic
    and fixed joints; mimic joints coupled or independent).

    Every dynamics method takes one state (each input of shape ``(n,)``) or a batch (each
    input ``(N, n)``, the result ``(N, ...)``, computed in parallel with the GIL released;
    see ``set_num_threads``). float64 arrays (C or Fortran order) are read in place, other
    inputs converted; results are new arrays. Bad shapes or non-finite values raise
    ``ModelError``.
    """

    @staticmethod
    def from_urdf(
        path: PathLike,
        gravity: ArrayLike = (0.0, 0.0, -9.81),
        mimic: str = "coupled",
        strict: bool = False,
    ) -> Model:
        """Loads a URDF file. ``mimic``: ``"coupled"`` (the coordinates are the independent
        joints, every term reduced: M_r = P' M P) or ``"independent"``. ``strict``: refuse
        what a lenient load accepts with a warning (see ``warnings``). Raises
        ``ModelError`` naming the file, the element and the reason."""
    @staticmethod
    def from_urdf_string(
        xml: str,
        gravity: ArrayLike = (0.0, 0.0, -9.81),
        mimic: str = "coupled",
        strict: bool = False,
        source: str = "<string>",
    ) -> Model:
        """Loads a URDF document held in a string (``source`` names it in errors)."""
    @property
    def dof(self) -> int:
        """Number of coordinates n."""
    @property
    def name(self) -> str:
        """The URDF ``<robot name>``."""
    @property
    def source(self) -> str:
        """The file path, or the string's label."""
    @property
    def joint_names(self) -> List[str]:
        """Names of the coordinates, in the order of q."""
    @property
    def all_joint_names(self) -> List[str]:
        """All moving joints, mimic joints included."""
    @property
    def body_names(self) -> List[str]:
        """The moving bodies (child link of each moving joint)."""
    @property
    def param_names(self) -> List[str]:
        """``<body>.<m|mcx|mcy|mcz|Ixx|Ixy|Iyy|Ixz|Iyz|Izz>``, 10 per body."""
    @property
    def num_params(self) -> int:
        """Number of inertial parameters p."""
    @property
    def params(self) -> FloatArray:
        """theta, ``(p,)``: per body [m, m cx, m cy, m cz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz]
        about the body's joint frame origin, in that frame (Y theta = M qdd + C qd + G)."""
    @property
    def gravity(self) -> FloatArray:
        """Gravity acceleration in the root frame [m/s^2]."""
    @property
    def mimic(self) -> List[MimicJoint]:
        """The coupled mimic joints: q_joint = multiplier * q_follows + offset."""
    @property
    def mimic_mode(self) -> str:
        """``"coupled"`` or ``"independent"``."""
    @property
    def warnings(self) -> List[str]:
        """What the load accepted with a remark (empty when nothing)."""
    @property
    def limits(self) -> Limits:
        """Joint limits of the coordinates (infinite where the URDF gives none)."""
    def with_params(self, theta: ArrayLike) -> Model:
        """A copy with the inertial parameters theta (physically checked)."""
    def with_gravity(self, g: ArrayLike) -> Model:
        """A copy with gravity g."""
    def rnea(self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike) -> FloatArray:
        """Inverse dynamics, eq (1): tau = M(q) qdd + C(q, qd) qd + G(q). ``(n,)`` or
        ``(N, n)``."""
    def mass_matrix(self, q: ArrayLike) -> FloatArray:
        """M(q) of eq (1), ``(n, n)`` or ``(N, n, n)``."""
    def coriolis(self, q: ArrayLike, qd: ArrayLike) -> FloatArray:
        """The Christoffel-consistent C(q, qd) of eq (1) (Mdot - 2C skew-symmetric)."""
    def generalized_gravity(self, q: ArrayLike) -> FloatArray:
        """G(q) of eq (1)."""
    def mdot(self, q: ArrayLike, qd: ArrayLike) -> FloatArray:
        """Mdot(q, qd), the time derivative of M along qd."""
    def forward_dynamics(self, q: ArrayLike, qd: ArrayLike, tau: ArrayLike) -> FloatArray:
        """qdd = M(q)^-1 (tau - C(q, qd) qd - G(q))."""
    def regressor(self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike) -> FloatArray:
        """The standard regressor, ``(n, p)``: M qdd + C qd + G = Y theta."""
    def regressor_slotine_li(
        self, q: ArrayLike, qd: ArrayLike, v: ArrayLike, a: ArrayLike
    ) -> FloatArray:
        """The Slotine-Li regressor: M a + C(q, qd) v + G = Y theta."""
    def regressor_paper(
        self, q: ArrayLike, qd: ArrayLike, a: ArrayLike, z: ArrayLike, t11: float
    ) -> FloatArray:
        """The paper's regressor, eq (47): M a - 1/2 Mdot z + t11 (C qd + G) = Y theta,
        with a = t11 qdd_r - T12 qd~ and z = z1."""
    def partition(self, unknown: Union[str, Sequence[str]]) -> Partition:
        """The psi / psi0 split of eq (47) for the unknown parameters (parameter names, or
        body names for all ten of a body)."""

@final
class Partition:
    """Y theta = psi theta_u + psi0 (eq 47): psi the columns of the unknown parameters,
    psi0 the known columns times the model's values."""

    @property
    def unknown(self) -> List[str]: ...
    @property
    def unknown_indices(self) -> IntArray: ...
    @property
    def known_indices(self) -> IntArray: ...
    @property
    def known_values(self) -> FloatArray: ...
    @property
    def num_params(self) -> int: ...
    def split(self, y: ArrayLike) -> Tuple[FloatArray, FloatArray]:
        """(psi, psi0) from a regressor Y ``(n, p)`` or a batch ``(N, n, p)``."""
    def assemble(self, theta_u: ArrayLike) -> FloatArray:
        """The full theta with theta_u at the unknown indices."""

@final
class Design:
    """T0 = [[T11, T12], [0, I]] (eq 12) and K of V (28), solving eq (22) (eq (32) with S)."""

    @property
    def n(self) -> int: ...
    @property
    def T11(self) -> FloatArray: ...
    @property
    def T12(self) -> FloatArray: ...
    @property
    def K(self) -> FloatArray: ...
    @property
    def T0(self) -> FloatArray: ...
    @property
    def gain(self) -> FloatArray:
        """R^-1 (S + B'T0): u* = -gain x~ (eqs 23, 31)."""
    @property
    def Q(self) -> FloatArray: ...
    @property
    def R(self) -> FloatArray: ...
    @property
    def S(self) -> Optional[FloatArray]: ...
    @property
    def residual(self) -> float:
        """Frobenius norm of the left side of eq (22) / (32)."""
    @property
    def scalar_t11(self) -> Optional[float]:
        """t11 when T11 = t11 I, else None."""
    @property
    def method(self) -> str: ...
    def as_dict(self) -> Dict[str, Any]:
        """The keys of ``optctl synth --json``."""

def synthesize(Q: Weight, R: Weight, S: Optional[ArrayLike] = None) -> Design:
    """Theorem 1 (eqs 22-26), or eqs (29)-(32) with the cross weight S: the same numbers
    as ``optctl synth``. Raises ``SynthError``."""

@disjoint_base
class Law:
    """A torque law of the paper on ``model`` with a design of Theorem 1: the base class of
    ``OptimalLaw`` and ``AdaptiveLaw`` (no constructor of its own)."""

    def torque(
        self, q: ArrayLike, qd: ArrayLike, q_r: ArrayLike, qd_r: ArrayLike, qdd_r: ArrayLike
    ) -> FloatArray:
        """The torque at the state and the reference sample: tau* of (36)/(37) for an
        ``OptimalLaw``, (48) with the current thetahat (unchanged) for an ``AdaptiveLaw``."""
    @property
    def z1(self) -> Optional[FloatArray]:
        """z1 = T11 qd~ + T12 q~ (12) at the last call."""
    @property
    def V(self) -> Optional[float]:
        """V (28) at the last call, on the law's model (an adaptive law's with that call's
        estimates)."""
    @property
    def design(self) -> Design: ...
    @property
    def model(self) -> Model: ...
    @property
    def dof(self) -> int: ...

@final
class OptimalLaw(Law):
    """The optimal torque law: eq (36), or (37) when T11 = t11 I, on ``model``."""

    def __new__(
        cls, model: Model, Q: Weight, R: Weight, S: Optional[ArrayLike] = None
    ) -> OptimalLaw: ...

@final
class AdaptiveLaw(Law):
    """The self-optimizing adaptive law (48)-(49): tau = (psi thetahat + psi0 + u*) / t11
    and thetahat' = -K_theta^-1 psi' z1. Needs T11 = t11 I. ``step(dt, ...)`` returns the
    torque to hold for a sample and advances thetahat by explicit Euler, as the
    sampled-data mode of ``optctl simulate`` does."""

    def __new__(
        cls,
        model: Model,
        Q: Weight,
        R: Weight,
        unknown: Union[str, Sequence[str]],
        k_theta: Weight,
        thetahat0: Optional[ArrayLike] = None,
        S: Optional[ArrayLike] = None,
    ) -> AdaptiveLaw: ...
    def thetahat_dot(
        self, q: ArrayLike, qd: ArrayLike, q_r: ArrayLike, qd_r: ArrayLike, qdd_r: ArrayLike
    ) -> FloatArray:
        """thetahat' of (49) with the current thetahat (unchanged)."""
    def step(
        self,
        dt: float,
        q: ArrayLike,
        qd: ArrayLike,
        q_r: ArrayLike,
        qd_r: ArrayLike,
        qdd_r: ArrayLike,
    ) -> FloatArray:
        """The torque (48) for the held sample; thetahat += dt * thetahat' (49)."""
    thetahat: FloatArray
    @property
    def unknown(self) -> List[str]: ...
    @property
    def unknown_indices(self) -> List[int]: ...
    @property
    def k_theta(self) -> FloatArray: ...
    @property
    def t11(self) -> float: ...
    def V_X(self, theta: ArrayLike) -> Optional[float]:
        """V_X (50) at the last call for the true values theta of the unknown parameters."""

def simulate(
    scenario: Union[PathLike, Dict[str, Any]], base_dir: Optional[PathLike] = None
) -> SimResult:
    """Runs a scenario (a TOML file, or a dict of its keys) as ``optctl simulate`` does.
    Raises ``ScenarioError`` (bad scenario) or ``SimulationError`` (failed run)."""

def simulate_toml(
    text: str, base_dir: Optional[PathLike] = None, name: str = "<string>"
) -> SimResult:
    """Runs a scenario given as TOML text."""

def set_num_threads(n: Optional[int]) -> None:
    """Threads for batches (None: OPTCTL_NUM_THREADS or the number of cores)."""

def get_num_threads() -> int: ...
def _rust_loop_seconds(
    model: Model, method: str, inputs: Sequence[ArrayLike], t11: float = 1.0, repeat: int = 5
) -> float: ...
def _rust_law_step_seconds(
    law: AdaptiveLaw, x: Sequence[Sequence[float]], count: int = 10000, repeat: int = 5
) -> float: ...
