"""optctl: the optimal and self-optimizing adaptive motion control of R. Johansson,
"Quadratic Optimization of Motion Coordination and Control" (IEEE TAC 1990), on any
fixed-base URDF manipulator.

- ``Model.from_urdf(path)``: the rigid-body terms of eq (1),
  ``M(q) qdd + C(q, qd) qd + G(q) = tau``, ``Mdot`` and the regressors (standard,
  Slotine-Li, the paper's eq (47)), for one state or a batch (parallel, the GIL released);
- ``synthesize(Q, R, S=None)``: T11, T12 and K of Theorem 1 (eqs 22-26; 29-32 with S);
- ``OptimalLaw`` (eqs 36/37) and ``AdaptiveLaw`` (eqs 48-49), both a ``Law``, for your own
  control loop;
- ``simulate(scenario)``: a closed-loop scenario run as ``optctl simulate`` runs it.

Errors: ``ModelError``, ``SynthError``, ``ScenarioError`` (subclasses of ValueError) and
``SimulationError`` (a RuntimeError), each with the message of the Rust library.
"""

from ._optctl import (
    AdaptiveLaw,
    Design,
    Law,
    Model,
    ModelError,
    OptimalLaw,
    Partition,
    ScenarioError,
    SimulationError,
    SynthError,
    __version__,
    get_num_threads,
    set_num_threads,
    simulate,
    simulate_toml,
    synthesize,
)
from ._types import Limits, MimicJoint, SimResult

__all__ = [
    "AdaptiveLaw",
    "Design",
    "Law",
    "Limits",
    "MimicJoint",
    "Model",
    "ModelError",
    "OptimalLaw",
    "Partition",
    "ScenarioError",
    "SimResult",
    "SimulationError",
    "SynthError",
    "__version__",
    "get_num_threads",
    "set_num_threads",
    "simulate",
    "simulate_toml",
    "synthesize",
]
