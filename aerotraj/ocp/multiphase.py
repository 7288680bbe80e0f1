"""Multi-phase optimal control: several phases, each a full problem statement, solved as one NLP.

A flight with stages (boost then coast, climb then cruise, a dropped store) is a
:class:`MultiPhaseProblem`: phases (:meth:`MultiPhaseProblem.phase`), each an
:class:`~aerotraj.ocp.problem.OptimalControlProblem` on its own model (the models may
differ: thrust on or off, with or without controls, time or range — 7.3.37 — as the
independent variable), joined by linkage constraints (:meth:`MultiPhaseProblem.link`),
with decision variables and parameters shared by all phases
(:meth:`MultiPhaseProblem.variable`, :meth:`MultiPhaseProblem.parameter`).

:meth:`MultiPhaseProblem.build` transcribes every phase with its own collocation blocks
(:class:`~aerotraj.ocp.transcription.CollocationSolver` with ``nlp=False``), places them
on one NLP vector ``[shared and phase decisions; states and controls of phase 1; …]``
with the phase parameters mapped onto one parameter vector (parameters of the same name
are one parameter), adds one block per link, and assembles the lot with
:func:`~aerotraj.ocp.blocks.assemble_nlp`: one Ipopt solve, automatically scaled like a
single phase (:mod:`aerotraj.ocp.scaling`). The objective is the sum of the phases'
objectives (:mod:`aerotraj.ocp.multiphase_solver`). The answer,
:class:`~aerotraj.ocp.multiphase_solver.MultiPhaseSolution`, holds one
:class:`~aerotraj.ocp.solution.Solution` per phase (``sol["coast"]``), so everything a
single-phase solution offers — trajectory, ``final``, ``verify()`` — works per phase.

Linkage. At an end of a phase (its ``"initial"`` or ``"final"`` point), a *point* is
the values of the phase's states, controls and independent variable (its span start or
end) by name. ``link(a, b)`` requires ``initial_b[n] = final_a[n] + jump[n]`` for every
state or independent variable ``n`` both points have (controls may jump; ``names=``
may join them, or a general link): the shared states (but where two phases' winds
differ, the ground velocity rather than the air-relative one, :mod:`aerotraj.ocp.airmass`),
the span ends of two phases in
the same independent variable, and across a change of independent variable the state
that was the independent variable (a time phase's span end equals the time state ``t``
of a range phase, whose span start equals the range state ``x_f`` of the time phase).
A link of span ends that are the same expression (``boost.span(0, t1)``,
``coast.span(t1, tf)``) adds no row (nor does a general link that is identically zero).
``link(a, b, expr=f, equals=…)`` instead constrains any expression ``f(point_a,
point_b)`` of the two points.

Branches and end points. Links form a tree, not only a chain: two phases linked from
the same phase branch the flight there (a rejected and a continued takeoff both start
at the engine failure). ``at=`` chooses which ends a link joins, as rockit's
``at_t0``/``at_tf`` and dymos's ``loc_a``/``loc_b`` do: ``("final", "initial")`` by
default, ``("initial", "initial")`` for phases leaving from the same start,
``("final", "final")`` for two branches that must end alike (the balanced field: the
rejected takeoff stops where the continued takeoff clears the obstacle,
``link(rto, climb, at=("final", "final"), names=["r"])``). A phase ends at a stated
event with :meth:`~aerotraj.ocp.problem.OptimalControlProblem.end_when`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Mapping

import casadi as ca

from ..model import Model, Var, _unknown
from .errors import ProblemError
from .problem import Decision, OptimalControlProblem
from .scaling import check_scale

__all__ = ["MultiPhaseProblem", "Link", "ENDS"]

#: The two end points of a phase a link may join.
ENDS = ("initial", "final")


@dataclass(frozen=True)
class Link:
    """A linkage between an end point of phase ``before`` and an end point of phase ``after``.

    Attributes
    ----------
    before, after : str
        Phase names.
    jump : dict
        ``point_after = point_before + jump`` per name: numbers, SX of shared variables
        and parameters, or callables ``jump(point_before) -> SX`` of the point before.
    expr : callable or None
        ``expr(point_before, point_after) -> SX``: a general link ``lower <= expr <= upper``
        instead of the continuity of the shared names.
    lower, upper : float
        Bounds of ``expr``.
    at : tuple of str
        The ends joined, ``(end of before, end of after)``, each ``"initial"`` or ``"final"``.
    names : tuple of str or None
        The names made continuous (None: every state and independent variable both have).
    """

    before: str
    after: str
    jump: dict
    expr: Callable | None
    lower: float
    upper: float
    at: tuple = ("final", "initial")
    names: tuple | None = None

    @property
    def continues(self) -> bool:
        """Whether ``after`` starts where ``before`` is (a continuity link onto its initial point)."""
        return self.expr is None and self.at[1] == "initial"


def _link_bound(value, side: str, before: str, after: str) -> float:
    """A general link's bound as a float: a number, not NaN (an infinite one is checked by the caller)."""
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ProblemError(f"general link {before!r} → {after!r}: {side} must be a number, got {value!r}") from None
    if math.isnan(number):
        raise ProblemError(f"general link {before!r} → {after!r}: {side} is NaN; give a number (equals= for an "
                           f"equality, lower=/upper= for a one-sided bound)")
    return number


class MultiPhaseProblem:
    """Phases joined by linkage constraints, solved as one direct-collocation NLP.

    Examples
    --------
    >>> mp = MultiPhaseProblem()                                          # doctest: +SKIP
    >>> t1 = mp.variable("t1", guess=0.05, lower=0.0, upper=0.2)          # doctest: +SKIP
    >>> boost = mp.phase("boost", rocket, intervals=10)                    # doctest: +SKIP
    >>> coast = mp.phase("coast", glider, intervals=10)                    # doctest: +SKIP
    >>> boost.span(0.0, t1); coast.span(t1, mp.variable("tf", guess=0.2))  # doctest: +SKIP
    >>> mp.link(boost, coast)                                              # doctest: +SKIP
    >>> coast.maximize(terminal="h")                                       # doctest: +SKIP
    >>> sol = mp.build().solve()                                           # doctest: +SKIP
    """

    def __init__(self):
        self.phases: dict[str, OptimalControlProblem] = {}
        self.variables: dict[str, Decision] = {}
        self.parameters: dict[str, tuple[Var, ca.SX, float]] = {}
        self.links: list[Link] = []
        self.scales: dict[str, float] = {}

    # -- declarations ------------------------------------------------------------------
    def _check_shared(self, name: str) -> None:
        if name in self.variables or name in self.parameters:
            raise ProblemError(f"name {name!r} is already a shared variable or parameter of this problem")
        for phase_name, phase in self.phases.items():
            if name in phase.model.parameter_names:
                raise ProblemError(f"{name!r} is a parameter of the model of phase {phase_name!r}: declare it in "
                                   f"that phase (phase.variable({name!r}, ...)) or give its value to "
                                   f"solve(parameters=...)")
            phase._check_new_name(name)

    def variable(self, name: str, *, guess: float, lower: float = -math.inf, upper: float = math.inf,
                 unit: str = "", description: str = "", scale: float | None = None) -> ca.SX:
        """Declare a decision variable shared by every phase (a switching time, a final time …).

        Parameters
        ----------
        name : str
            Identifier, not a signal of any phase's model.
        guess : float
            Initial guess, within the bounds.
        lower, upper : float
            Bounds (default none).
        unit, description : str
            Documentation.
        scale : float, optional
            Its typical magnitude (default automatic, :mod:`aerotraj.ocp.scaling`).

        Returns
        -------
        casadi.SX
            Its symbol, for the phases' spans, conditions and objectives.
        """
        if not isinstance(name, str) or not name.isidentifier():
            raise ProblemError(f"name must be an identifier string, got {name!r}")
        self._check_shared(name)
        lower, upper, guess = float(lower), float(upper), float(guess)
        if not lower <= guess <= upper:
            raise ProblemError(f"variable {name!r}: guess {guess} is outside its bounds [{lower}, {upper}]")
        dec = Decision(Var(name, unit, description), ca.SX.sym(name), lower, upper, guess)
        self.variables[name] = dec
        if scale is not None:
            self.scales[name] = check_scale(name, scale)
        for phase in self.phases.values():
            phase.variables[name] = dec
            phase.scales.update(self.scales)
        return dec.symbol

    def parameter(self, name: str, value: float, *, unit: str = "", description: str = "") -> ca.SX:
        """Declare numeric data shared by every phase, which a re-solve may change.

        Parameters
        ----------
        name : str
            Identifier, not a signal or parameter of any phase's model.
        value : float
            Default value.
        unit, description : str
            Documentation.

        Returns
        -------
        casadi.SX
            Its symbol.
        """
        if not isinstance(name, str) or not name.isidentifier():
            raise ProblemError(f"name must be an identifier string, got {name!r}")
        self._check_shared(name)
        entry = (Var(name, unit, description, value), ca.SX.sym(name), float(value))
        self.parameters[name] = entry
        for phase in self.phases.values():
            phase.parameters[name] = entry
        return entry[1]

    def phase(self, name: str, model: Model, **options) -> OptimalControlProblem:
        """Add a phase on ``model`` and return its statement, to be completed like any problem.

        Parameters
        ----------
        name : str
            Phase name (an identifier): ``solution[name]``, ``guess={name: ...}``.
            Add the phases in the order of the flight (a branch after the phase it
            leaves from): the default guess of a phase starts at the point it is
            linked from, or where the one added before it ends.
        model : Model
            Its dynamics (phases may have different models).
        **options
            Mesh options of :class:`~aerotraj.ocp.problem.OptimalControlProblem`
            (``intervals``, ``degree``, ``points``, ``mesh``, ``control_degree``,
            ``continuous_controls``, ``limits``).

        Returns
        -------
        OptimalControlProblem
            The phase's statement, which knows the shared variables and parameters.
        """
        if not isinstance(name, str) or not name.isidentifier():
            raise ProblemError(f"phase name must be an identifier string, got {name!r}")
        if name in self.phases:
            raise ProblemError(f"there is already a phase {name!r}; phases: {', '.join(self.phases)}")
        phase = OptimalControlProblem(model, **options)
        for shared in (*self.variables, *self.parameters):
            if shared in model.parameter_names or shared in model.signal_names:
                raise ProblemError(f"the model of phase {name!r} has a signal or parameter {shared!r}, already a "
                                   f"shared variable or parameter of this problem: rename one of them")
        phase.variables.update(self.variables)
        phase.parameters.update(self.parameters)
        phase.scales.update(self.scales)
        self.phases[name] = phase
        return phase

    def _phase_name(self, phase) -> str:
        for name, p in self.phases.items():
            if p is phase or name == phase:
                return name
        raise ProblemError(_unknown("phase", str(phase), list(self.phases)) if isinstance(phase, str)
                           else "link() takes phases made by this problem's phase() (or their names)")

    def link(self, before, after, *, at=("final", "initial"), names=None, jump: Mapping | None = None,
             expr: Callable | None = None, equals=None, lower=None, upper=None) -> None:
        """Join an end point of phase ``before`` to an end point of phase ``after``.

        Parameters
        ----------
        before, after : OptimalControlProblem or str
            Two phases (or their names). Several phases linked from the same ``before``
            branch the flight there.
        at : (str, str), optional
            Which ends are joined, ``(end of before, end of after)``, each ``"initial"``
            or ``"final"``: ``("final", "initial")`` (default) continues ``before`` into
            ``after``; ``("initial", "initial")`` starts both at one point;
            ``("final", "final")`` makes two branches end alike.
        names : sequence of str, optional
            The names made continuous (states, the independent variable, controls):
            default every state and independent variable both points have.
        jump : mapping of name to float, SX or callable, optional
            ``point_after = point_before + jump`` for these names (a dropped mass:
            ``{"m": -dm}``); the others are continuous. Values may use shared variables
            and parameters, or be callables ``jump(point_before) -> SX`` of the point
            before (the dict ``expr`` receives): the jump of an air-relative velocity
            where the wind changes, ``{"u": lambda end: -dW * ca.cos(end["theta"])}``.
            Continuity carries each state's value across, except where both models
            declare air-relative velocity states (``Model.air_velocity``, the rigid-body
            models' ``u, v, w``) and their winds differ: there the ground velocity
            carries across and the air-relative velocity jumps by itself
            (:mod:`aerotraj.ocp.airmass`, 7.3.14); a jump stated for any of those states
            replaces that automatic one.
        expr : callable, optional
            ``expr(point_before, point_after) -> SX`` of the two points (dicts of the
            phases' states, controls and independent variable by name, and shared
            symbols): a general link, ``lower <= expr <= upper`` (or ``equals``),
            instead of continuity.
        equals, lower, upper : float, optional
            Bounds of ``expr``.
        """
        a, b = self._phase_name(before), self._phase_name(after)
        if a == b:
            raise ProblemError(f"link({a!r}, {b!r}): a phase cannot be linked to itself")
        if isinstance(at, str) or len(tuple(at)) != 2 or any(end not in ENDS for end in at):
            raise ProblemError(f"link({a!r}, {b!r}): at= must be a pair of ends, each 'initial' or 'final' "
                               f"(e.g. at=('final', 'final')), got {at!r}")
        at = tuple(at)
        if names is not None:
            if isinstance(names, str) or not all(isinstance(n, str) for n in names) or not names:
                raise ProblemError(f"link({a!r}, {b!r}): names= must be a non-empty list of signal names, "
                                   f"got {names!r}")
            names = tuple(names)
        if expr is None:
            if equals is not None or lower is not None or upper is not None:
                raise ProblemError("equals=, lower= and upper= bound a general link: give expr= too")
            if names is not None and jump and any(n not in names for n in jump):
                raise ProblemError(f"link({a!r}, {b!r}): jump= names {[n for n in jump if n not in names]} "
                                   f"outside names={list(names)}")
            self.links.append(Link(a, b, dict(jump or {}), None, 0.0, 0.0, at, names))
            return
        if jump or names is not None:
            raise ProblemError("give either jump=/names= (continuity) or expr= (a general link), not both")
        if not callable(expr):
            raise ProblemError(f"expr must be a callable expr(point_before, point_after) -> SX, "
                               f"got {type(expr).__name__}")
        if equals is not None:
            if lower is not None or upper is not None:
                raise ProblemError("a general link takes either equals= or lower=/upper=, not both")
            lower = upper = equals
        if lower is None and upper is None:
            raise ProblemError("a general link needs equals=, lower= or upper=")
        lo = -math.inf if lower is None else _link_bound(lower, "lower", a, b)
        hi = math.inf if upper is None else _link_bound(upper, "upper", a, b)
        if equals is not None and math.isinf(lo):
            raise ProblemError(f"general link {a!r} → {b!r}: equals={lo} is no value to reach; give a finite "
                               f"number, or lower=/upper= for a one-sided bound")
        if lo == math.inf or hi == -math.inf:
            side = "lower" if lo == math.inf else "upper"
            raise ProblemError(f"general link {a!r} → {b!r}: {side}={lo if side == 'lower' else hi} admits no "
                               f"value; leave {side} out for no bound")
        if lo > hi:
            raise ProblemError(f"general link {a!r} → {b!r}: lower {lo} exceeds upper {hi}")
        self.links.append(Link(a, b, {}, expr, lo, hi, at))

    def source(self, name: str) -> tuple[str, str] | None:
        """The phase ``name`` continues from and its end, ``(phase, "final" or "initial")``, or None.

        The first continuity link onto the phase's initial point (:meth:`link`): a
        branch starts where its source is.

        Parameters
        ----------
        name : str
            A phase name.
        """
        for link in self.links:
            if link.after == name and link.continues:
                return link.before, link.at[0]
        return None

    def build(self, **options):
        """Transcribe every phase and the links into one NLP and create its Ipopt solver.

        Parameters
        ----------
        **options
            ``tol``, ``ipopt`` options and ``scaling`` as for
            :class:`~aerotraj.ocp.transcription.CollocationSolver`.

        Returns
        -------
        MultiPhaseSolver
            :class:`aerotraj.ocp.multiphase_solver.MultiPhaseSolver`, reusable for re-solves.
        """
        from .multiphase_solver import MultiPhaseSolver

        if not self.phases:
            raise ProblemError("no phases: add them with phase(name, model, ...)")
        for name, phase in self.phases.items():
            try:
                phase.validate()
            except ProblemError as err:
                raise ProblemError(f"phase {name!r}: {err}") from None
        return MultiPhaseSolver(self, **options)


