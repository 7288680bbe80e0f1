"""What the planar and the 3-D launch share: limits, the mesh rule, solver reuse, arc checks.

Both :class:`~aerotraj.launch.ProjectileLaunch` (7.3.35 in the vertical plane) and
:class:`~aerotraj.launch.Launch3D` (the six-degree-of-freedom arrow) pose the same
questions with the same statements — a square range-domain target NLP (7.3.37: span
``0 → D``, final height ``z_f = −H``), its time-domain twin for the steep high arc, and a
maximum-range NLP — and answer them the same way:

* the NLPs are built once per kind and mesh and re-solved for new data; a solve starts
  from a guess computed from its arguments alone (the vacuum flight, 7.3.36 without
  drag), never from an earlier answer unless the caller passes one, so an answer does
  not depend on what ran before. For the same reason every NLP's scales are set when it
  is stated, from the vacuum flight of the reference shot (the case's launch speed, 100
  yd, still air), by the rule of :func:`aerotraj.ocp.scaling.name_scale`: the automatic
  scaling would otherwise size them from the starting point of whichever solve came
  first;
* the range-domain mesh has ``intervals`` per 100 yd of distance, capped at
  :data:`MAX_SPANS` hundred-yard spans;
* a solve is an answer only when its solver says it converged (Newton, or Ipopt's
  ``Solve_Succeeded``/``Solved_To_Acceptable_Level``: a ``Feasible_Point_Found`` is not
  a converged root and may sit beyond the maximum range);
* the low arc is told from the high one by ``dθ0/dH > 0`` (raising the target raises
  the low-arc launch and lowers the high-arc one);
* requests outside the model are refused before any solver call: a wind at least as
  fast as the arrow (7.3.33–7.3.35 assume a small incidence), a line of sight above the
  elevation limit in still air (every flight runs below its launch line, and the
  range-domain equations divide by ``dx_f/dt``, which vanishes at 90°).
"""

from __future__ import annotations

import math

import numpy as np

from ..ocp import SOLVERS, OptimalControlProblem, ProblemError, Solution
from ..ocp.scaling import name_scale
from ..units import convert

__all__ = ["LaunchSolvers", "ELEVATION_LIMITS", "TARGET_SPAN", "MAX_SPANS", "SMALL_ALPHA", "DIRECT_LOW_LIMIT",
           "BRANCH_STEP", "CONVERGED", "MAX_REMEMBERED", "record", "json_number", "converged", "failure",
           "check_wind", "check_line_of_sight", "limit_note"]

#: Elevation limits of a launch [rad]: the range-domain equations (7.3.37) need θ0 inside (−90°, 90°).
ELEVATION_LIMITS = (math.radians(-89.5), math.radians(89.5))
#: The span [ft] (100 yd) the target mesh is sized for; longer distances get proportionally more intervals.
TARGET_SPAN = 300.0
#: Most 100-yd spans a target mesh may have (30 000 ft: far beyond any arrow's reach, a bound on memory).
MAX_SPANS = 100
#: Largest incidence [rad] the small-angle projectile model (7.3.34, α ≈ w/u) is trusted to.
SMALL_ALPHA = math.radians(15.0)
#: Upper bound [rad] of θ0 in the direct low-arc solve (above it, the arcs are parted by the envelope).
DIRECT_LOW_LIMIT = math.radians(60.0)
#: Raise of the target [ft] by which the low arc is told from the high one (dθ0/dH > 0 on the low arc).
BRANCH_STEP = 1e-3
#: Most maximum-range answers one launch object remembers (each a function of its launch data alone).
MAX_REMEMBERED = 64
#: Ipopt statuses that are a converged answer (Newton's converged roots report the first).
CONVERGED = ("Solve_Succeeded", "Solved_To_Acceptable_Level")


def converged(sol: Solution) -> bool:
    """Whether ``sol`` is a converged answer: successful and of a status in :data:`CONVERGED`.

    Parameters
    ----------
    sol : Solution
        A solve of a launch NLP.
    """
    return bool(sol.success) and sol.status in CONVERGED


def failure(sol: Solution) -> str:
    """Why ``sol`` is no answer: its message, with Ipopt's unconverged statuses and the elevation limits named.

    Parameters
    ----------
    sol : Solution
        A solve that :func:`converged` refuses.
    """
    text = sol.message
    if sol.success:                           # reported successful, but not a converged status
        text = (f"Ipopt stopped at {sol.status} after {sol.iterations} iterations: a feasible point, not a "
                f"converged answer (near the maximum range it may lie beyond it)")
    return text + limit_note(sol.variables.get("theta0", math.nan))


def limit_note(theta0: float) -> str:
    """A note naming the elevation limit when ``theta0`` [rad] sits on it (empty otherwise).

    Parameters
    ----------
    theta0 : float
        Launch elevation of a solve's last iterate [rad].
    """
    for limit in ELEVATION_LIMITS:
        if abs(theta0 - limit) < 1e-6:
            return (f"; the launch elevation ran into the model's limit {math.degrees(limit):g}° (the "
                    f"range-domain equations 7.3.37 hold only for |θ0| < 90°): the answer, if any, lies outside "
                    f"the model")
    return ""


def check_wind(speed: float, vector) -> None:
    """Refuse a wind that overtakes the arrow or blows across it at least as fast: outside the model.

    The arrow leaves the bow at ``speed`` along its axis relative to the ground (7.3.36),
    so its airspeed along the axis of a level launch is ``speed − V_wx``: a tailwind
    ``V_wx ≥ speed`` overtakes it (the air meets it from behind), and a wind across the
    shot ``|(V_wy, V_wz)| ≥ speed`` meets it at 45° or more; 7.3.33–7.3.35 describe an
    arrow flying nose-first at a small incidence. A headwind of any strength is inside.

    Parameters
    ----------
    speed : float
        Launch speed relative to the ground [ft/s].
    vector : sequence of float
        Wind vector ``(V_wx, V_wy, V_wz)`` in the frame of the shot (x_f toward the target) [ft/s].
    """
    V_wx, V_wy, V_wz = (float(v) for v in vector)
    across = math.hypot(V_wy, V_wz)
    if not V_wx < speed:
        raise ProblemError(f"wind: a tailwind of {V_wx:.6g} ft/s overtakes the arrow launched at {speed:.6g} ft/s "
                           f"(outside the model: 7.3.33-7.3.35 describe an arrow flying nose-first through the "
                           f"air); give a tailwind below the launch speed or a faster launch")
    if not across < speed:
        raise ProblemError(f"wind: {across:.6g} ft/s across the shot is at least the launch speed {speed:.6g} ft/s, "
                           f"outside the model: the arrow would meet the air at 45° or more, but 7.3.33-7.3.35 "
                           f"assume a small incidence; give a crosswind and vertical wind below the launch speed")


def check_line_of_sight(D: float, H: float, still_air: bool) -> None:
    """Refuse, in still air, a target above the elevation limit: outside the model.

    Gravity bends every flight below its launch line (dθ/dt = −g cos θ / V, 7.3.35), so a
    target at the line-of-sight elevation ``atan2(H, D)`` needs θ0 above it.

    Parameters
    ----------
    D, H : float
        Horizontal distance and height of the target [ft].
    still_air : bool
        No wind (in a wind the argument does not hold, and nothing is refused).
    """
    sight = math.atan2(H, D)
    if still_air and sight >= ELEVATION_LIMITS[1]:
        raise ProblemError(f"the target lies {math.degrees(sight):.4g}° above the horizontal, outside the model: "
                           f"every flight runs below its launch line, so it needs θ0 above the "
                           f"{math.degrees(ELEVATION_LIMITS[1]):g}° elevation limit of the range-domain equations "
                           f"(7.3.37 hold only for |θ0| < 90°)")


def json_number(value: float):
    """``value`` as a float, or None when it is not finite (JSON has no NaN).

    Parameters
    ----------
    value : float
        A number.
    """
    return float(value) if math.isfinite(value) else None


def record(result, miss_ft: float, theta: float, alpha: float) -> dict:
    """The JSON record of a launch answer (degrees, seconds, ft/s, yards, inches; ``None`` where no number).

    Shared by :meth:`LaunchResult.record` and :meth:`AimResult.record`. ``miss_in`` is the
    height of the re-simulated answer above the target at its distance [in].

    Parameters
    ----------
    result : LaunchResult or AimResult
        The answer (``success``, ``message``, ``elevation``, ``time_of_flight``, ``speed``,
        ``range``, ``height``, ``max_range``).
    miss_ft : float
        Height of the re-simulated flight above the target [ft] (NaN without an answer).
    theta, alpha : float
        Elevation and angle of attack of the arrow at the target [rad].
    """
    out = {
        "success": bool(result.success),
        "message": result.message,
        "elevation_deg": json_number(math.degrees(result.elevation)),
        "time_of_flight_s": json_number(result.time_of_flight),
        "speed_ft_s": json_number(result.speed),
        "theta_deg": json_number(math.degrees(theta)),
        "alpha_deg": json_number(math.degrees(alpha)),
        "miss_in": json_number(convert(miss_ft, "ft", "in")),
        "range_yd": json_number(convert(result.range, "ft", "yd")),
        "target_height_in": json_number(convert(result.height, "ft", "in")),
    }
    if result.max_range is not None:
        out["max_range_yd"] = json_number(convert(result.max_range[0], "ft", "yd"))
        out["max_range_elevation_deg"] = json_number(math.degrees(result.max_range[1]))
    return out


class LaunchSolvers:
    """The launch NLPs of one projectile, built on first use and re-solved (the shared skeleton).

    One statement for both (:meth:`statement`); a subclass gives its models (``model``
    along x_f, ``time_model``), ``case``, the name of the distance (:attr:`DISTANCE`),
    its kinds, the launch state (:meth:`initial_states`), the final conditions
    besides the height (:attr:`LEVEL`) and the range-domain guess
    (:meth:`range_guess`). This class keeps the built solvers — never an answer — and
    applies the mesh rule, the solver choice and the arc check.

    Parameters
    ----------
    intervals, degree, points
        Collocation mesh of the range-domain target NLP per 100 yd (see
        :class:`~aerotraj.ocp.OptimalControlProblem`).
    time_intervals : int
        Intervals of the time-domain (high-arc) NLP.
    solver : {"auto", "ipopt", "newton"}
        Default solver of the square target NLPs.
    build_options : dict, optional
        Options of :meth:`OptimalControlProblem.build`.
    """

    def __init__(self, *, intervals: int, degree: int, points: str, time_intervals: int, solver: str,
                 build_options: dict | None = None):
        self.default_solver = self._method(solver, "solver")
        self._mesh = dict(intervals=intervals, degree=degree, points=points)
        self._time_mesh = dict(intervals=time_intervals, degree=degree, points=points)
        self._build_options = dict(build_options or {})
        self._solvers: dict = {}
        self._references: dict = {}
        self._remembered: dict = {}

    def remembered(self, key: tuple, compute):
        """The successful answer of ``compute()`` for ``key``, computed once (at most :data:`MAX_REMEMBERED` kept).

        Only answers that are functions of ``key`` alone (deterministic computations from
        the arguments, no earlier answer involved) may be remembered: a remembered answer
        is then the one a fresh object would compute. Failures are not kept.

        Parameters
        ----------
        key : tuple
            Everything the answer depends on.
        compute : callable
            ``compute()`` → a result with ``success``.
        """
        if key in self._remembered:
            return self._remembered[key]
        result = compute()
        if result.success:
            if len(self._remembered) >= MAX_REMEMBERED:
                self._remembered.pop(next(iter(self._remembered)))     # the oldest
            self._remembered[key] = result
        return result

    #: Name of the target's distance in the NLPs (the span of the range domain).
    DISTANCE = "D"
    #: The kinds of :meth:`statement` this launch poses.
    KINDS: tuple = ("target", "target_time", "max_range")
    #: States held at 0 at the target besides the height (the crossrange of a 3-D shot).
    LEVEL: tuple = ()

    def statement(self, kind: str, intervals: int | None = None) -> OptimalControlProblem:
        """The problem statement of ``kind`` (``intervals`` overrides the range-domain mesh).

        ``"target"``: range domain (7.3.37), span ``0 → D`` (data), final ``z_f = −H``
        (and the :attr:`LEVEL` states 0).
        ``"target_time"``: time domain, free final time ``T``, final ``x_f = D`` and the
        same conditions (the high arc, whose steep descent the range domain resolves
        poorly: ``dx_f/dt → 0``).
        ``"max_range"``: range domain, ``D`` a decision, maximised, same final conditions.
        ``"max_height"``: range domain, span ``0 → D`` (data), the height at ``D``
        maximised: the launch whose flight touches the envelope of all flights at ``D``,
        which parts the low arc from the high one.

        Parameters
        ----------
        kind : str
            Which problem, one of :attr:`KINDS`.
        intervals : int, optional
            Mesh intervals instead of the default for that problem.
        """
        if kind not in self.KINDS:
            raise ProblemError(f"kind must be one of {', '.join(map(repr, self.KINDS))}, got {kind!r}")
        time_domain = kind == "target_time"
        mesh = self._time_mesh if time_domain else self.range_mesh(kind)
        if intervals and not time_domain:
            mesh = {**mesh, "intervals": intervals}
        ocp = OptimalControlProblem(self.time_model if time_domain else self.model, **mesh)
        H = ocp.parameter("H", 0.0, unit="ft", description="target height above the launch point")
        V0 = ocp.parameter("V0", self.case.V0, unit="ft/s", description="launch speed relative to the ground")
        theta0 = ocp.variable("theta0", guess=0.1, lower=ELEVATION_LIMITS[0], upper=ELEVATION_LIMITS[1],
                              unit="rad", description="launch elevation")
        x0 = self.initial_states(ocp, theta0, V0, time_domain)
        if kind == "max_range":
            D = ocp.variable(self.DISTANCE, guess=300.0, lower=1.0, upper=1e6, unit="ft", description="range")
            ocp.maximize(terminal=D)
        else:
            D = ocp.parameter(self.DISTANCE, 300.0, unit="ft", description="horizontal distance of the target")
        if time_domain:
            T = ocp.variable("T", guess=2.0, lower=1e-3, upper=1e3, unit="s", description="time of flight")
            ocp.span(0.0, T)
            ocp.initial_state(x0)
            ocp.final("x_f", equals=D, name="range")
        else:
            ocp.span(0.0, D)
            ocp.initial_state(x0)
        if kind == "max_height":
            ocp.maximize(terminal=-self.model["z_f"])
            return ocp
        for name in self.LEVEL:
            ocp.final(name, equals=0.0, name="crossrange")
        ocp.final("z_f", equals=-H, name="height")
        return ocp

    def range_mesh(self, kind: str) -> dict:
        """The range-domain mesh of ``kind`` (the target mesh per 100 yd unless a subclass says otherwise).

        Parameters
        ----------
        kind : str
            One of :attr:`KINDS`.
        """
        return self._mesh

    def initial_states(self, ocp: OptimalControlProblem, theta0, V0, time_domain: bool) -> dict:
        """The launch state of the statement (a subclass gives it; it may add decisions such as the azimuth).

        Parameters
        ----------
        ocp : OptimalControlProblem
            The statement being written.
        theta0, V0 : SX
            Its launch elevation (a decision) and speed (a parameter).
        time_domain : bool
            Whether time (``x_f`` a state, starting at 0) or range (``t`` a state) is independent.
        """
        raise NotImplementedError

    def solver(self, kind: str, intervals: int | None = None):
        """The built NLP of :meth:`statement` ``kind`` (built on first use, then reused).

        Parameters
        ----------
        kind : str
            Which problem (see :meth:`statement`).
        intervals : int, optional
            Mesh intervals instead of the default for that problem.
        """
        key = (kind, intervals)
        if key not in self._solvers:
            statement = self.statement(kind, intervals)
            for name, value in self.reference_scales(statement, kind).items():
                if name not in statement.scales:
                    statement.scale(name, value)
            self._solvers[key] = statement.build(**self._build_options)
        return self._solvers[key]

    def reference_scales(self, statement, kind: str) -> dict:
        """Scales of a statement's states and decisions from the reference shot alone (see the module).

        The vacuum flight over 100 yd at the case's launch speed in still air, sampled
        along the span, launched as the problem ``kind`` is first tried: the direct
        low-arc start for a target, the vacuum high arc for the time-domain target, 45°
        for the maximum range, the vacuum envelope angle for the greatest height; each
        name sized by
        :func:`~aerotraj.ocp.scaling.name_scale` from its magnitudes there and its bounds
        (``x_f`` by the span, a free range by the span, a free time by the flight time).

        Parameters
        ----------
        statement : OptimalControlProblem
            A launch statement of this object.
        kind : str
            Its kind (see :meth:`statement`).
        """
        V0, g = self.case.V0, self.case.g
        theta = {"target_time": self.vacuum_elevation(TARGET_SPAN, V0, g, "high"), "max_range": 0.25 * math.pi,
                 "max_height": min(math.atan(V0**2 / (g * TARGET_SPAN)), math.radians(85.0))}.get(
            kind, min(self.vacuum_elevation(TARGET_SPAN, V0, g, "low"), 0.5 * DIRECT_LOW_LIMIT))
        params = {"V0": V0, "V_wx": 0.0, "V_wy": 0.0, "V_wz": 0.0, "H": 0.0, "R": TARGET_SPAN, "D": TARGET_SPAN}
        guess = self.range_guess(theta, params)
        s = np.linspace(0.0, TARGET_SPAN, 201)
        flight_time = TARGET_SPAN / (V0 * math.cos(theta))
        values = {"x_f": [TARGET_SPAN], "R": [TARGET_SPAN], "D": [TARGET_SPAN], "T": [flight_time]}
        for name, value in guess.items():
            values[name] = np.abs(np.broadcast_to(value(s) if callable(value) else value, s.shape)).tolist()
        scales = {name: name_scale(None, [], values.get(name, []), []) for name in statement.model.state_names}
        for name, decision in statement.variables.items():
            scales[name] = name_scale(None, [], values.get(name, []), [decision.lower, decision.upper])
        return scales

    def target_intervals(self, D: float) -> int:
        """Intervals of the range-domain NLPs for distance ``D``: ``intervals`` per 100 yd (at most :data:`MAX_SPANS`).

        Parameters
        ----------
        D : float
            Horizontal distance of the target [ft].
        """
        spans = max(1, math.ceil(D / TARGET_SPAN - 1e-9))
        if spans > MAX_SPANS:
            raise ProblemError(f"distance {D:.6g} ft is beyond the largest span a launch mesh is sized for, "
                               f"{MAX_SPANS * TARGET_SPAN:g} ft ({MAX_SPANS} × 100 yd): far beyond any "
                               f"arrow's reach; give a nearer target")
        return self._mesh["intervals"] * spans

    @staticmethod
    def _method(solver: str | None, name: str = "solver") -> str:
        if solver not in SOLVERS:
            raise ProblemError(f"{name} must be one of {', '.join(map(repr, SOLVERS))}, got {solver!r}")
        return solver

    def _chosen(self, solver: str | None) -> str:
        return self.default_solver if solver is None else self._method(solver)

    def _direct_low(self, D: float, params: dict, theta_vacuum: float, method: str) -> Solution | None:
        """The low arc solved directly, bounded by :data:`DIRECT_LOW_LIMIT`; None if not.

        First from the :meth:`reference` solution of the same mesh, then from the vacuum
        guess: both starts are functions of the arguments and the mesh alone.
        """
        intervals = self.target_intervals(D)
        nlp = self.solver("target", intervals)
        bounds = {"theta0": (ELEVATION_LIMITS[0], DIRECT_LOW_LIMIT)}
        reference = self.reference(intervals)
        vacuum = self.range_guess(min(theta_vacuum, 0.5 * DIRECT_LOW_LIMIT), params)
        for start in ((reference, vacuum) if reference is not None else (vacuum,)):
            sol = nlp.solve(params, guess=start, bounds=bounds, solver="newton" if method == "auto" else method)
            if converged(sol) and sol.variables["theta0"] < DIRECT_LOW_LIMIT and self.on_low_arc(nlp, sol, params):
                return sol
        return None

    #: Model parameters of the wind in the NLPs (all zero in the reference shot).
    WIND: tuple = ("V_wx", "V_wy", "V_wz")

    def reference(self, intervals: int) -> Solution | None:
        """The reference shot of the target mesh with ``intervals``: the start of every direct low-arc solve.

        The low arc at the end of the mesh's ``k`` spans, ``k × 100 yd`` (or, beyond the
        reach, ``(k − ½) × 100 yd``), on level ground, in still air, at the case's launch
        speed, solved (Newton) from the vacuum guess on first use and kept: a function of
        the mesh and the case alone, never of an earlier request. None if neither
        converges (the vacuum guess is then used alone).

        Parameters
        ----------
        intervals : int
            Intervals of the target mesh (:meth:`target_intervals`).
        """
        if intervals not in self._references:
            self._references[intervals] = None
            spans = intervals / self._mesh["intervals"]
            for D in (spans * TARGET_SPAN, (spans - 0.5) * TARGET_SPAN):
                params = {"H": 0.0, "V0": self.case.V0, self.DISTANCE: D, **dict.fromkeys(self.WIND, 0.0)}
                theta = min(self.vacuum_elevation(D, self.case.V0, self.case.g, "low"), 0.5 * DIRECT_LOW_LIMIT)
                sol = self.solver("target", intervals).solve(
                    params, guess=self.range_guess(theta, params),
                    bounds={"theta0": (ELEVATION_LIMITS[0], DIRECT_LOW_LIMIT)}, solver="newton")
                if converged(sol):
                    self._references[intervals] = sol
                    break
        return self._references[intervals]

    def range_guess(self, theta0: float, params: dict) -> dict:
        """The range-domain vacuum guess at ``theta0`` for the data ``params`` (a subclass gives it).

        Parameters
        ----------
        theta0 : float
            Launch elevation [rad].
        params : dict
            The NLP's data.
        """
        raise NotImplementedError

    @staticmethod
    def vacuum_elevation(R: float, V0: float, g: float, arc: str, H: float = 0.0) -> float:
        """Vacuum elevation that reaches height ``H`` at range ``R`` [rad] (a guess).

        ``tan θ0 = (V0² ∓ sqrt(V0⁴ − g (g R² + 2 H V0²))) / (g R)`` (low arc −, high +);
        on level ground ½ asin(gR/V0²) and 90° minus it. Out of vacuum reach: 45°.

        Parameters
        ----------
        R : float
            Range to the target [ft].
        V0 : float
            Launch speed [ft/s].
        g : float
            Gravity [ft/s²].
        arc : {"low", "high"}
            Which of the two vacuum solutions.
        H : float
            Target height above the launch point [ft].
        """
        disc = V0**4 - g * (g * R**2 + 2.0 * H * V0**2)
        if disc < 0.0:
            return 0.25 * math.pi
        root = math.sqrt(disc)
        return math.atan((V0**2 - root if arc == "low" else V0**2 + root) / (g * R))

    @staticmethod
    def on_low_arc(nlp, sol: Solution, params: dict) -> bool:
        """Whether ``sol`` is the low arc: ``dθ0/dH > 0`` there.

        One Newton re-solve, started from ``sol``, for the target raised by
        :data:`BRANCH_STEP`: on the low arc a higher target needs a higher launch, on the
        high arc a lower one. Nothing of the re-solve is kept.

        Parameters
        ----------
        nlp : CollocationSolver
            The target NLP ``sol`` solves.
        sol : Solution
            The answer to check.
        params : dict
            Its data (``H`` the target height [ft]).
        """
        raised = nlp.solve({**params, "H": params["H"] + BRANCH_STEP}, guess=sol, solver="newton")
        return converged(raised) and raised.variables["theta0"] > sol.variables["theta0"]

    @staticmethod
    def incidence_note(incidence: float) -> str:
        """The note of an answer whose largest incidence [rad] exceeds :data:`SMALL_ALPHA` (empty otherwise).

        Parameters
        ----------
        incidence : float
            Largest angle of attack (or total incidence) along the flight [rad].
        """
        if incidence <= SMALL_ALPHA:
            return ""
        return (f"; note: the incidence reaches {math.degrees(incidence):.1f}° on this flight, but 7.3.33–7.3.35 "
                f"assume small angles: the answer holds for the model, not for a real arrow")
