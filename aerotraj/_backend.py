"""One numpy/CasADi dispatcher, so each formula of the math layer is written once.

:func:`dispatch` looks at the kinds of a function's arguments and returns the
operations to evaluate the formula with: :data:`NUMPY` (elementwise, broadcasting) if
no argument is a CasADi matrix, else a :class:`CasadiOps` whose results are of the
widest CasADi kind among the arguments (``MX`` over ``SX`` over ``DM``). Both offer
the same names -- elementary functions (``sin``, ``exp``, ``erf``, ``fmax``, ...),
``where``, ``args`` (convert inputs), ``scalar`` (convert a result), ``vec`` and
``mat`` (build a vector or a matrix of the result kind from entries), ``vertcat``
(stack entries as they are, CasADi's own kind rules) -- and ``is_casadi``.
:func:`numeric` gives the values of a numeric argument for domain checks.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

__all__ = ["CASADI_TYPES", "NUMPY", "CasadiOps", "NumpyOps", "casadi_kinds", "dispatch",
           "is_symbolic", "numeric"]

CASADI_TYPES = (ca.SX, ca.MX, ca.DM)


def casadi_kinds(args, found=None):
    """The set of CasADi types among the arguments (searching lists and tuples)."""
    found = set() if found is None else found
    for a in args:
        if isinstance(a, CASADI_TYPES):
            found.add(type(a))
        elif isinstance(a, (list, tuple)):
            casadi_kinds(a, found)
    return found


def is_symbolic(*args) -> bool:
    """True if any argument (or element of a list/tuple argument) is a CasADi matrix."""
    return bool(casadi_kinds(args))


class NumpyOps:
    """Elementwise numpy versions of the operations the formulas use."""

    is_casadi = False

    sin = staticmethod(np.sin)
    cos = staticmethod(np.cos)
    sqrt = staticmethod(np.sqrt)
    exp = staticmethod(np.exp)
    log1p = staticmethod(np.log1p)
    erf = staticmethod(np.vectorize(math.erf, otypes=[float]))
    atan2 = staticmethod(np.arctan2)
    hypot = staticmethod(np.hypot)
    abs = staticmethod(np.abs)
    fmax = staticmethod(np.maximum)
    floor = staticmethod(np.floor)
    ceil = staticmethod(np.ceil)
    where = staticmethod(np.where)

    @staticmethod
    def args(*xs):
        return tuple(np.asarray(x, dtype=float) for x in xs)

    @staticmethod
    def scalar(x):
        x = np.asarray(x, dtype=float)
        return float(x) if x.ndim == 0 else x

    @staticmethod
    def vec(*entries):
        parts = np.broadcast_arrays(*[np.asarray(e, dtype=float) for e in entries])
        return np.stack(parts)

    @staticmethod
    def vertcat(*parts):
        return np.stack([np.asarray(p, dtype=float) for p in parts])

    @staticmethod
    def mat(rows):
        flat = [e for row in rows for e in row]
        parts = np.broadcast_arrays(*[np.asarray(e, dtype=float) for e in flat])
        return np.stack(parts).reshape((len(rows), len(rows[0])) + parts[0].shape)


class CasadiOps:
    """CasADi versions; results are converted to one CasADi kind (MX, SX or DM)."""

    is_casadi = True

    sin = staticmethod(ca.sin)
    cos = staticmethod(ca.cos)
    sqrt = staticmethod(ca.sqrt)
    exp = staticmethod(ca.exp)
    log1p = staticmethod(ca.log1p)
    erf = staticmethod(ca.erf)
    atan2 = staticmethod(ca.atan2)
    hypot = staticmethod(ca.hypot)
    abs = staticmethod(ca.fabs)
    fmax = staticmethod(ca.fmax)
    floor = staticmethod(ca.floor)
    ceil = staticmethod(ca.ceil)

    def __init__(self, kind):
        self.kind = kind

    @staticmethod
    def where(cond, a, b):
        return ca.if_else(cond, a, b)

    @staticmethod
    def args(*xs):
        return tuple(ca.DM(x) if isinstance(x, (np.ndarray, list, tuple)) else x for x in xs)

    def scalar(self, x):
        return x if isinstance(x, self.kind) else self.kind(x)

    @staticmethod
    def _entry(x):
        if isinstance(x, CASADI_TYPES) and not x.is_scalar():
            raise ValueError(
                "functions returning a matrix or vector need scalar (1×1) CasADi "
                f"arguments, got a {x.size1()}×{x.size2()} {type(x).__name__}")
        return x

    vertcat = staticmethod(ca.vertcat)

    def vec(self, *entries):
        return self.scalar(ca.vertcat(*[self._entry(e) for e in entries]))

    def mat(self, rows):
        return self.scalar(ca.vertcat(*[ca.horzcat(*[self._entry(e) for e in row])
                                        for row in rows]))


NUMPY = NumpyOps()
_CASADI = {kind: CasadiOps(kind) for kind in (ca.MX, ca.SX, ca.DM)}


def dispatch(*args):
    """The operations for these arguments: CasADi if any is a CasADi matrix, else numpy.

    The CasADi result kind is the widest among the arguments: MX, then SX, then DM.
    """
    kinds = casadi_kinds(args)
    for kind in (ca.MX, ca.SX, ca.DM):
        if kind in kinds:
            return _CASADI[kind]
    return NUMPY


def numeric(x):
    """The values of a numeric argument as an ndarray, or None for SX/MX symbols."""
    if isinstance(x, (ca.SX, ca.MX)):
        return None
    if isinstance(x, ca.DM):
        arr = np.array(x, dtype=float)
        return arr.reshape(()) if x.is_scalar() else arr.reshape(-1) if x.is_vector() else arr
    return np.asarray(x, dtype=float)
