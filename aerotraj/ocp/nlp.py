"""Solving one assembled NLP with Ipopt: the core shared by one-phase and multi-phase problems.

A transcription (:class:`~aerotraj.ocp.transcription.PhaseTranscription`, or the phases and
links of a :class:`~aerotraj.ocp.multiphase_solver.MultiPhaseSolver`) yields blocks, which
:func:`~aerotraj.ocp.blocks.assemble_nlp` turns into an NLP with its derivative
functions. :class:`NLPCore` owns everything about solving it: the Ipopt options, the cold
instance and (created on first use) the warm instance on the same functions, the scaled
NLP Ipopt sees (:mod:`aerotraj.ocp.scaling`), and the conversion of the answer and its
multipliers back to natural units. It holds no answer: each :meth:`NLPCore.solve` depends
only on its arguments — the starting point, the scales and, for a warm start, the
multipliers passed in.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Mapping

import casadi as ca
import numpy as np

from ._buffers import BufferedCall
from .scaling import Scales, scaled_nlp

__all__ = ["NLPCore", "NLPResult", "IPOPT_DEFAULTS", "IPOPT_WARM"]

#: Ipopt options of every solve unless overridden (quiet; exact Hessian; MUMPS is the
#: only linear solver here, and its scaling passes cost more than they give on these
#: small, well-scaled KKT systems).
IPOPT_DEFAULTS = {
    "print_level": 0,
    "sb": "yes",
    "hessian_approximation": "exact",
    "mumps_permuting_scaling": 0,
    "mumps_scaling": 0,
    "max_iter": 200,
}

#: Extra Ipopt options of a warm start: from the given primal-dual point, barely pushed
#: off its bounds, with a small barrier parameter.
IPOPT_WARM = {
    "warm_start_init_point": "yes",
    "warm_start_bound_push": 1e-9,
    "warm_start_bound_frac": 1e-9,
    "warm_start_slack_bound_push": 1e-9,
    "warm_start_slack_bound_frac": 1e-9,
    "warm_start_mult_bound_push": 1e-11,
    "mu_init": 1e-9,
}


@dataclass(frozen=True)
class NLPResult:
    """One Ipopt solve in natural units.

    Attributes
    ----------
    nlp : dict
        ``x``, ``f``, ``g``, ``lam_x``, ``lam_g`` (natural units).
    stats : dict
        Ipopt's statistics with ``"solver": "ipopt"``.
    elapsed : float
        Wall time of the Ipopt call [s].
    row_scales : ndarray or None
        The scale of every constraint row in this solve (None without scaling).
    """

    nlp: dict
    stats: dict
    elapsed: float
    row_scales: np.ndarray | None


class NLPCore:
    """An assembled NLP and its Ipopt instances (cold, and warm on first use).

    Parameters
    ----------
    nlp : dict
        ``{"x", "p", "f", "g"}`` of :func:`aerotraj.ocp.blocks.assemble_nlp`.
    derivatives : dict
        Its ``grad_f``, ``jac_g`` and ``hess_lag`` Functions.
    name : str
        Name of the CasADi solver.
    tol : float
        Ipopt's convergence tolerance.
    ipopt : mapping, optional
        Further Ipopt options (without the ``ipopt.`` prefix), overriding
        :data:`IPOPT_DEFAULTS`.
    scaling : bool
        Ipopt sees the NLP in scaled variables, rows and objective.

    Attributes
    ----------
    nlp, derivatives : dict
        The natural NLP and its derivative functions (the Newton solver uses them).
    options : dict
        The options of the cold instance (``ipopt.`` prefixed).
    scaling : bool
    n_variables, n_constraints : int
    """

    def __init__(self, nlp: dict, derivatives: dict, *, name: str, tol: float, ipopt: Mapping | None,
                 scaling: bool):
        self.nlp, self.derivatives, self.scaling, self.name = nlp, derivatives, bool(scaling), name
        self.n_variables, self.n_constraints = nlp["x"].numel(), nlp["g"].numel()
        opts = {"print_time": False, "no_nlp_grad": True, "calc_lam_p": False, "ipopt.tol": float(tol)}
        user = dict(ipopt or {})
        opts.update({f"ipopt.{k}": v for k, v in {**IPOPT_DEFAULTS, **user}.items()})
        self.options = opts
        self._warm_options = {**opts, **{f"ipopt.{k}": v for k, v in {**IPOPT_WARM, **user}.items()}}
        self._ipopt_nlp = scaled_nlp(nlp, derivatives) if self.scaling else (nlp, derivatives)
        self._cold = self._instance(name, opts)
        self._warm = None

    def _instance(self, name: str, options: dict) -> BufferedCall:
        nlp, derivatives = self._ipopt_nlp
        return BufferedCall(ca.nlpsol(name, "ipopt", nlp, {**options, **derivatives}))

    def solve(self, *, x0, p, lbx, ubx, lbg, ubg, scales: Scales | None, multipliers=None) -> NLPResult:
        """One Ipopt solve from ``x0``: cold, or warm from the given ``multipliers``.

        Parameters
        ----------
        x0, p, lbx, ubx, lbg, ubg : ndarray
            Starting point, parameters and bounds in natural units.
        scales : Scales or None
            The scales of this solve (required with ``scaling``).
        multipliers : tuple of ndarray, optional
            ``(lam_x, lam_g)`` of a previous answer (natural units): a warm start from
            that primal-dual point with :data:`IPOPT_WARM`; None: a cold start.
        """
        if multipliers is None:
            ipopt, (lam_x, lam_g) = self._cold, (np.zeros(self.n_variables), np.zeros(self.n_constraints))
        else:
            if self._warm is None:
                self._warm = self._instance(f"{self.name}_warm", self._warm_options)
            ipopt, (lam_x, lam_g) = self._warm, multipliers
        args = dict(x0=x0, p=p, lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg, lam_x0=lam_x, lam_g0=lam_g)
        tic = time.perf_counter()
        if self.scaling:
            nlp = scales.natural_result(ipopt.named(**scales.scaled_arguments(**args)))
        else:
            nlp = ipopt.named(**args)
        elapsed = time.perf_counter() - tic
        return NLPResult(nlp, {**ipopt.stats(), "solver": "ipopt"}, elapsed,
                         scales.g if self.scaling else None)
