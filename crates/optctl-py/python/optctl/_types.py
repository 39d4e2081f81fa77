"""Types of the values optctl returns, for annotations (``from optctl import SimResult``)."""

from __future__ import annotations

import os
from typing import Any, Dict, List, TypedDict, Union

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]
#: Anything numpy turns into a float64 array (float64 arrays are read without a copy).
ArrayLike = npt.ArrayLike
#: A weight: a number (times I), a diagonal (1-D) or a matrix (2-D).
Weight = Union[float, npt.ArrayLike]
PathLike = Union[str, "os.PathLike[str]"]


class MimicJoint(TypedDict):
    """A coupled mimic joint: ``q_joint = multiplier * q_follows + offset``."""

    joint: str
    follows: str
    multiplier: float
    offset: float


class Limits(TypedDict):
    """Joint limits of the coordinates (infinite where the URDF gives none)."""

    lower: FloatArray
    upper: FloatArray
    velocity: FloatArray
    effort: FloatArray


class SimResult(TypedDict):
    """What ``simulate`` returns: one row per log sample, the summary (the keys of
    summary.json) and the run's names and design."""

    t: FloatArray
    q: FloatArray
    qd: FloatArray
    q_r: FloatArray
    tau: FloatArray
    u: FloatArray
    V: FloatArray
    V_X: FloatArray
    J: FloatArray
    J_eq52: FloatArray
    J_star: FloatArray
    L: FloatArray
    L_star: FloatArray
    dVdt: FloatArray
    dVXdt: FloatArray
    thetahat: FloatArray
    summary: Dict[str, Any]
    name: str
    joint_names: List[str]
    theta_names: List[str]
    design: Any
