"""Pick CasADi or numpy for a computation from the kinds of its arguments.

Functions of the pure-math layer accept floats, numpy arrays and CasADi SX/MX/DM and
return the same kind: with any CasADi argument the CasADi namespace is used, otherwise
numpy. The numpy namespace adds the CasADi names the formulas use (``vertcat``).
"""

from __future__ import annotations

import types

import casadi as ca
import numpy as np

_CASADI_TYPES = (ca.SX, ca.MX, ca.DM)


def is_symbolic(*args) -> bool:
    """True if any argument (or element of a list/tuple argument) is a CasADi matrix."""
    for a in args:
        if isinstance(a, _CASADI_TYPES):
            return True
        if isinstance(a, (list, tuple)) and is_symbolic(*a):
            return True
    return False


def _np_vertcat(*parts):
    return np.stack([np.asarray(p, dtype=float) for p in parts])


NUMPY = types.SimpleNamespace(
    vertcat=_np_vertcat, sin=np.sin, cos=np.cos, tan=np.tan, sqrt=np.sqrt, arctan2=np.arctan2,
    atan2=np.arctan2, arcsin=np.arcsin, asin=np.arcsin, fabs=np.abs, name="numpy",
)


def namespace(*args):
    """``casadi`` if any argument is a CasADi matrix, else the numpy shim :data:`NUMPY`."""
    return ca if is_symbolic(*args) else NUMPY
