"""Controls of a run: constant, piecewise constant on a grid, or a feedback law."""

from __future__ import annotations

from typing import Mapping

import casadi as ca
import numpy as np

from ..model import Model, ModelInputError

__all__ = ["PiecewiseConstant", "ControlLaw"]


class PiecewiseConstant:
    """Controls held constant on each interval of a grid of the independent variable.

    Parameters
    ----------
    grid : array_like, shape (n + 1,)
        Strictly increasing break points ``s_0 < … < s_n`` (unit of the independent
        variable); value ``k`` acts on ``[s_k, s_{k+1})``. The run must lie inside
        ``[s_0, s_n]``.
    values : mapping of str to array_like (n,), or array_like (n, nu)
        Control values by name (every control of the model), or a table with one row
        per interval and the controls in model order.

    Examples
    --------
    >>> u = PiecewiseConstant([0.0, 1.0, 2.0], {"X": [10.0, 0.0]})
    >>> u.grid.tolist(), u.values["X"].tolist()
    ([0.0, 1.0, 2.0], [10.0, 0.0])
    """

    def __init__(self, grid, values):
        breaks = np.asarray(grid, dtype=float)
        if breaks.ndim != 1 or breaks.size < 2 or not np.all(np.isfinite(breaks)) or np.any(np.diff(breaks) <= 0):
            raise ModelInputError("PiecewiseConstant: grid must be a finite, strictly increasing 1-D array "
                                  f"of at least 2 break points, got {grid!r}")
        n = breaks.size - 1
        if isinstance(values, Mapping):
            table = {}
            for name, column in values.items():
                column = np.asarray(column, dtype=float).reshape(-1)
                if column.size != n or not np.all(np.isfinite(column)):
                    raise ModelInputError(f"PiecewiseConstant: control {name!r} needs {n} finite values "
                                          f"(one per interval of the grid), got {column.size}")
                table[name] = column
        else:
            table = np.asarray(values, dtype=float)
            table = table.reshape(n, -1) if table.ndim == 1 and table.size == n else table
            if table.ndim != 2 or table.shape[0] != n or not np.all(np.isfinite(table)):
                raise ModelInputError(f"PiecewiseConstant: values must be finite with one row per interval "
                                      f"({n} rows), got shape {np.shape(values)}")
        self.grid = breaks
        self.values = table

    def matrix(self, model: Model) -> np.ndarray:
        """The values as an array (nu, n) in the model's control order.

        Parameters
        ----------
        model : Model
            The model whose controls the values are.
        """
        if isinstance(self.values, dict):
            try:
                rows = [model.control_vector({k: v[i] for k, v in self.values.items()})
                        for i in range(self.grid.size - 1)]
            except ModelInputError as err:
                raise ModelInputError(f"u: {err}") from None
            return np.array(rows).T.reshape(model.nu, -1)
        if self.values.shape[1] != model.nu:
            raise ModelInputError(f"u: PiecewiseConstant has {self.values.shape[1]} columns, model "
                                  f"{model.name!r} has {model.nu} controls: {', '.join(model.control_names)}")
        return self.values.T.copy()


class ControlLaw:
    """The controls of one run, from the ``u`` argument of :func:`~aerotraj.simulate.simulate`.

    Parameters
    ----------
    model : Model
        The model.
    u : None, mapping, sequence, PiecewiseConstant, casadi.SX or callable
        See :func:`~aerotraj.simulate.simulate`.

    Attributes
    ----------
    law : casadi.SX or None
        The feedback law (nu, 1) in the states, parameters and ``s``, or None.
    key : hashable
        ``"open"``, or a key identifying the feedback law (for the compiled cache).
    breaks : ndarray or None
        Break points of piecewise-constant controls.
    """

    def __init__(self, model: Model, u):
        self.law, self.key, self.breaks, self._table = None, "open", None, None
        if u is None and model.nu == 0:
            self._table = np.zeros((0, 1))
            return
        if isinstance(u, PiecewiseConstant):
            self.breaks, self._table = u.grid, u.matrix(model)
            return
        if callable(u) and not isinstance(u, (ca.SX, ca.MX, ca.DM)):
            u = u(model.s, {n: model[n] for n in model.state_names})
        if isinstance(u, ca.SX) or (isinstance(u, Mapping) and any(isinstance(v, ca.SX) for v in u.values())):
            self.law = _feedback(model, u)
            self.key = ("feedback", str(self.law))
            return
        if isinstance(u, (ca.MX, ca.DM)):
            raise ModelInputError("u: give a feedback law as an SX expression of the model's symbols "
                                  "(model['theta'], model.s), or numbers for constant controls")
        if model.nu == 0 and u is not None and np.size(u if not isinstance(u, Mapping) else list(u)):
            raise ModelInputError(f"u: model {model.name!r} has no controls; leave u out")
        try:
            self._table = model.control_vector(u).reshape(-1, 1)
        except ModelInputError as err:
            raise ModelInputError(f"u: {err}") from None

    def on(self, S: np.ndarray) -> np.ndarray:
        """Open-loop controls on each interval of the grid ``S``, shape (nu, len(S) - 1).

        Parameters
        ----------
        S : ndarray
            Increasing points of the independent variable.
        """
        if self.law is not None:                        # feedback: the integrator has no control input
            return np.zeros((self.law.numel(), S.size - 1))
        if self._table.shape[0] == 0:
            return np.empty((0, S.size - 1))
        if self.breaks is None:
            return np.repeat(self._table, S.size - 1, axis=1)
        if S[0] < self.breaks[0] or S[-1] > self.breaks[-1]:
            raise ModelInputError(f"u: the piecewise-constant controls cover [{self.breaks[0]:g}, "
                                  f"{self.breaks[-1]:g}] but the run spans [{S[0]:g}, {S[-1]:g}]")
        k = np.clip(np.searchsorted(self.breaks, S[:-1], side="right") - 1, 0, self.breaks.size - 2)
        return self._table[:, k]


def _feedback(model: Model, u) -> ca.SX:
    """A feedback law as a column (nu, 1) of expressions of the states, parameters and s."""
    if isinstance(u, Mapping):
        missing = [n for n in model.control_names if n not in u]
        unknown = [n for n in u if n not in model.control_names]
        if missing or unknown:
            raise ModelInputError(f"u: the feedback law must give every control {list(model.control_names)} "
                                  f"(missing {missing}, unknown {unknown})")
        u = ca.vertcat(*[ca.SX(u[n]) for n in model.control_names])
    u = ca.SX(u)
    if u.numel() != model.nu:
        raise ModelInputError(f"u: the feedback law has {u.numel()} elements, model {model.name!r} has "
                              f"{model.nu} controls: {', '.join(model.control_names)}")
    law = ca.Function("law", [model.x, model.p, model.s], [u], {"allow_free": True})
    if law.has_free():
        stray = [str(v) for v in law.free_sx()]
        raise ModelInputError(f"u: the feedback law depends on {stray}, which are not states, parameters "
                              f"or the independent variable {model.independent.name!r} of model {model.name!r}")
    return ca.reshape(u, model.nu, 1)
