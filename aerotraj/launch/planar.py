"""Launch-angle problems of a projectile: hit a target, reach the farthest.

The arrow of Example 7.3.4 (model 7.3.35) is written with downrange distance as the
independent variable (7.3.37): the span is simply ``0 → R``, the target height is a
final state condition and no free time is needed. The problems are built once each
and re-solved for new data (range, height, launch speed, wind):

* **target** — find the elevation θ0 with ``z_f(R) = −H``: a square NLP (one decision,
  one final condition). Its two roots are the low and the high arc; the high arc comes
  down steeply, where ``dx_f/dt → 0`` and the range domain resolves it poorly, so it is
  solved in the time domain with a free final time ``T`` and ``x_f(T) = R``;
* **maximum range** — maximise the span end ``R`` (a decision) subject to
  ``z_f(R) = −H``: the reachability check, and the best figure for a target beyond it;
* **envelope** — maximise the height at ``R``: the flight touching the envelope of all
  flights there parts the low arc from the high one (on level ground both also lie on
  either side of the maximum-range angle; above it, both may lie above that angle).

The launch state: the arrow leaves the bow at ``V0`` relative to the ground along its
axis, with no rotation (7.3.36), so its air-relative body velocity is that minus the
wind in body axes, ``[u, w] = [V0, 0] − R_eb [V_wx, V_wz]`` (7.3.13, 7.1.1); a headwind
``W_h > 0`` is ``V_wx = −W_h``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from .. import frames
from ..models.projectile import ARROW_7_3_4, ProjectileCase
from ..models.wind import Wind, along_wind
from ..model import ModelInputError
from ..ocp import OptimalControlProblem, ProblemError, Solution
from ..units import convert
from .base import ELEVATION_LIMITS, LaunchSolvers, check_line_of_sight, check_wind, converged, failure, record

__all__ = ["ProjectileLaunch", "LaunchResult", "launch_state"]

#: Launch angles [deg] of the flights that start the maximum-range NLP.
SCAN_DEGREES = (5.0, 15.0, 25.0, 35.0, 45.0, 55.0, 65.0, 75.0, 85.0)


def launch_state(V0, theta0, V_wx=0.0, V_wz=0.0) -> dict:
    """Initial state of a projectile launched along its axis at ``V0`` relative to the ground.

    Parameters
    ----------
    V0 : float or SX
        Launch speed relative to the ground [ft/s].
    theta0 : float or SX
        Launch elevation [rad].
    V_wx, V_wz : float or SX
        Constant wind in Earth axes [ft/s] (7.3.14).

    Returns
    -------
    dict
        ``u, w`` (air-relative, 7.1.1 with 7.3.13), ``q = 0``, ``theta = theta0``.
    """
    R_eb = frames.earth_to_body(0.0, theta0, 0.0)
    wind_x = R_eb[0, 0] * V_wx + R_eb[0, 2] * V_wz
    wind_z = R_eb[2, 0] * V_wx + R_eb[2, 2] * V_wz
    return {"u": V0 - wind_x, "w": -wind_z, "q": 0.0, "theta": theta0}


@dataclass(frozen=True)
class LaunchResult:
    """Answer of a launch problem (radians and feet; convert at the edges).

    Attributes
    ----------
    success : bool
        A valid answer was found.
    message : str
        What happened; for an unreachable target, the maximum range and its angle.
    elevation : float
        Launch elevation θ0 [rad] (NaN on failure).
    range : float
        Downrange distance of the target or the maximum range [ft].
    height : float
        Height of the target above the launch point [ft].
    time_of_flight : float
        [s].
    speed : float
        Airspeed at the target [ft/s].
    theta : float
        Elevation angle of the arrow at the target [rad].
    alpha : float
        Angle of attack at the target [rad].
    solution : Solution or None
        The collocation solution (None when no NLP was solved for this answer).
    max_range : tuple of float or None
        ``(range [ft], elevation [rad])`` of the maximum range, when it was computed.
    """

    success: bool
    message: str
    elevation: float
    range: float
    height: float
    time_of_flight: float = math.nan
    speed: float = math.nan
    theta: float = math.nan
    alpha: float = math.nan
    solution: Solution | None = field(default=None, repr=False)
    max_range: tuple | None = None

    def miss(self) -> float:
        """Re-simulated vertical miss at the target range [ft] (CVODES, see Solution.verify)."""
        if self.solution is None:
            raise ValueError("no solution to verify: " + self.message)
        return self.solution.verify().final_residuals["height"]

    def record(self) -> dict:
        """The answer as a JSON record (degrees, seconds, ft/s, yards, inches; ``None`` where no number).

        ``miss_in`` is the height of the answer re-simulated with CVODES above the target
        at the target range (negative: below it); :meth:`miss` is the residual of the
        final condition on z_f (positive down), hence the sign.
        """
        miss_ft = -self.miss() if self.success else math.nan
        return record(self, miss_ft, self.theta, self.alpha)


class ProjectileLaunch(LaunchSolvers):
    """Launch-angle problems of a projectile, built once and re-solved.

    Parameters
    ----------
    case : ProjectileCase
        The projectile (default the arrow of Example 7.3.4, V0 = 210 ft/s).
    intervals, degree, points
        Collocation mesh of the range-domain target problem per 100 yd of range (see
        :class:`OptimalControlProblem`); the default, 6 intervals of 5 Legendre points,
        meets the elevation to about 1e-9° at 100 yd (a 250-yd target gets 18).
    range_intervals : int
        Intervals of the maximum-range problem (about three times the 100-yd span).
    time_intervals : int
        Intervals of the time-domain (high-arc) problem.
    ipopt : dict, optional
        Extra Ipopt options.
    solver : {"auto", "ipopt", "newton"}
        Solver of the target problems (see :meth:`CollocationSolver.solve`; the maximum
        range and the envelope are optimisations, always Ipopt's). ``"auto"``, the
        default: Newton on the collocation equations for the direct low-arc solve of
        :meth:`elevation` (from the vacuum guess or this configuration's last answer) and
        for the warm re-solves of :meth:`resolve`, Ipopt if Newton fails; Ipopt for the
        bounded solves of the careful path (high arc, or a direct solve that failed): the
        same answer to 1e-9°, the solve about six times faster (0.5 ms against 3.1 ms for the
        100-yd target here, ``benchmarks/bow_elevation.py``).
    """

    def __init__(self, case: ProjectileCase = ARROW_7_3_4, *, intervals: int = 6, degree: int = 5,
                 points: str = "legendre", range_intervals: int = 16, time_intervals: int = 60,
                 ipopt: dict | None = None, solver: str = "auto"):
        super().__init__(intervals=intervals, degree=degree, points=points, time_intervals=time_intervals,
                         solver=solver, build_options={"ipopt": ipopt})
        self.case = case
        self.time_model = case.model()
        self.model = self.time_model.with_independent("x_f")
        self._range_mesh = dict(intervals=range_intervals, degree=degree, points=points)

    # -- the problem statement ---------------------------------------------------------------
    DISTANCE = "R"
    WIND = ("V_wx",)
    KINDS = ("target", "target_time", "max_range", "max_height")

    def range_mesh(self, kind: str) -> dict:
        """The range-domain mesh of ``kind``: ``range_intervals`` for the maximum range, else the target mesh.

        Parameters
        ----------
        kind : str
            One of :attr:`KINDS`.
        """
        return self._range_mesh if kind == "max_range" else self._mesh

    def initial_states(self, ocp: OptimalControlProblem, theta0, V0, time_domain: bool) -> dict:
        """The launch state (7.3.36 with the wind, :func:`launch_state`) at the origin.

        Parameters
        ----------
        ocp : OptimalControlProblem
            The statement being written.
        theta0, V0 : SX
            Its launch elevation and speed.
        time_domain : bool
            Time (``x_f`` a state) or range (``t`` a state) independent.
        """
        x0 = launch_state(V0, theta0, ocp["V_wx"], ocp["V_wz"])
        return {**x0, "x_f": 0.0, "z_f": 0.0} if time_domain else {**x0, "t": 0.0, "z_f": 0.0}

    # -- guesses ---------------------------------------------------------------------------
    def vacuum_guess(self, theta0: float, V0: float, wind: float = 0.0, along: str = "x_f") -> dict:
        """The vacuum flight of a launch at ``theta0`` as a guess, along range or time.

        Range domain: ``t = x / (V0 cos θ0)``, ``z_f = −x tan θ0 + g x² / (2 V0² cos² θ0)``;
        time domain: ``x_f = V0 cos θ0 t``, ``z_f = −V0 sin θ0 t + g t²/2``; θ along the
        vacuum flight path, u the vacuum airspeed, w = q = 0.

        Parameters
        ----------
        theta0 : float
            Launch elevation [rad].
        V0 : float
            Launch speed [ft/s].
        wind : float
            Headwind [ft/s] of the launch data (``−V_wx``); the guess's airspeed ``u`` is
            the vacuum ground speed relative to the air.
        along : {"x_f", "t"}
            Independent variable of the guess: range or time.
        """
        g = self.case.g
        vx, vz0 = V0 * math.cos(theta0), V0 * math.sin(theta0)

        def time(s):
            return s / vx if along == "x_f" else s

        def climb(s):
            return vz0 - g * time(s)

        guess = {"theta0": theta0, "u": lambda s: np.hypot(vx + wind, climb(s)), "w": 0.0, "q": 0.0,
                 "z_f": lambda s: -vz0 * time(s) + 0.5 * g * time(s) ** 2,
                 "theta": lambda s: np.arctan2(climb(s), vx)}
        guess["t" if along == "x_f" else "x_f"] = (lambda s: s / vx) if along == "x_f" else (lambda s: vx * s)
        return guess

    def flight(self, theta0: float, data: dict) -> dict | None:
        """CVODES flight (time domain) launched at ``theta0`` until it descends through ``H``.

        Integrated in one-second pieces, each stopping at the descent through ``H``, so
        nothing is integrated far past the target (7.3.35 assumes small α: long after a
        steep flight has come down, the equations leave their domain and stiffen).

        Parameters
        ----------
        theta0 : float
            Launch elevation [rad].
        data : dict
            Launch data by name: ``V0`` launch speed [ft/s], ``H`` target height [ft],
            ``V_wx`` wind [ft/s] (and ``R`` the target range [ft] where used).

        Returns
        -------
        dict or None
            ``{"t": times, state name: values}`` [s, model units], or None if the flight
            does not come down to the target height within the vacuum flight time.
        """
        from ..simulate import Stop, simulate

        g, climb = self.case.g, data["V0"] * math.sin(theta0)
        if climb**2 < 2.0 * g * data["H"]:
            return None                                       # above the vacuum apex: never reached
        longest = 1.1 * (climb + math.sqrt(climb**2 - 2.0 * g * data["H"])) / g     # drag shortens it
        x = {**launch_state(data["V0"], theta0, data["V_wx"]), "x_f": 0.0, "z_f": 0.0}
        names, pieces, t0 = self.time_model.state_names, [], 0.0
        while t0 < longest:
            piece = simulate(self.time_model, x, p={"V_wx": data["V_wx"]}, span=(t0, t0 + 1.0),
                             stop=Stop("h", data["H"], direction=-1), grid=21, rtol=1e-8, atol=1e-8)
            pieces.append(piece)
            if piece.meta["stop"] is not None:
                out = {"t": np.concatenate([pieces[0].grid] + [q.grid[1:] for q in pieces[1:]])}
                out.update({n: np.concatenate([pieces[0][n]] + [q[n][1:] for q in pieces[1:]]) for n in names})
                return out
            x, t0 = {n: piece.final[n] for n in names}, t0 + 1.0
        return None

    def simulated_guess(self, theta0: float, data: dict) -> dict | None:
        """Range-domain guess from :meth:`flight`: states along ``x_f``, ``theta0`` and ``R``.

        Parameters
        ----------
        theta0 : float
            Launch elevation [rad].
        data : dict
            Launch data by name: ``V0`` launch speed [ft/s], ``H`` target height [ft],
            ``V_wx`` wind [ft/s] (and ``R`` the target range [ft] where used).
        """
        flight = self.flight(theta0, data)
        if flight is None:
            return None
        x = flight["x_f"]
        guess = {n: (lambda s, y=flight[n]: np.interp(s, x, y)) for n in self.model.state_names}
        return {**guess, "theta0": theta0, "R": float(x[-1])}

    def high_arc_guess(self, R: float, data: dict, lo: float, hi: float) -> dict | None:
        """Time-domain guess of the high arc: the :meth:`flight` landing nearest ``R``.

        The landing range falls as θ0 rises above the maximum-range angle, so a short
        bisection on θ0 in ``[lo, hi]`` finds a flight that nearly reaches the target.

        Parameters
        ----------
        R : float
            Target range [ft].
        data : dict
            Launch data by name: ``V0`` launch speed [ft/s], ``H`` target height [ft],
            ``V_wx`` wind [ft/s] (and ``R`` the target range [ft] where used).
        lo, hi : float
            Bracket of launch elevations [rad] to bisect, above the maximum-range angle.
        """
        best = None
        for _ in range(8):                                   # θ0 to (hi − lo)/256: a guess
            theta = 0.5 * (lo + hi)
            flight = self.flight(theta, data)
            if flight is None:
                hi = theta
                continue
            best = (theta, flight)
            if flight["x_f"][-1] > R:
                lo = theta
            else:
                hi = theta
        if best is None:
            return None
        theta, flight = best
        t = flight["t"]
        guess = {n: (lambda s, y=flight[n]: np.interp(s, t, y)) for n in self.time_model.state_names}
        return {**guess, "theta0": theta, "T": float(t[-1])}

    # -- answers -----------------------------------------------------------------------------
    def _data(self, height, speed, wind):
        V0 = self.case.V0 if speed is None else float(speed)
        for name, val in (("speed", V0), ("height", height)):
            if not math.isfinite(val):
                raise ProblemError(f"{name} must be finite, got {val}")
        if not V0 > 0:
            raise ProblemError(f"speed must be positive, got {V0} ft/s")
        try:
            V_wx = along_wind(wind)
        except ModelInputError as err:
            raise ProblemError(str(err)) from None
        check_wind(V0, (V_wx, 0.0, 0.0))
        return {"H": float(height), "V0": V0, "V_wx": V_wx}

    def max_range(self, *, height: float = 0.0, speed: float | None = None, wind: "Wind | float" = 0.0) -> LaunchResult:
        """Launch angle of maximum range at a target height (level ground for ``height = 0``).

        The NLP starts from the longest of the flights of :meth:`scan` (a start computed
        from the arguments alone), and if that fails, from the next longest; the answer is
        kept for the same data, so a repeated call returns it without a solve. A result
        with ``success=False`` says only that the optimum was not found: its message gives
        the longest scanned flight, a lower bound of the range.

        Parameters
        ----------
        height : float
            Target height above the launch point [ft].
        speed : float, optional
            Launch speed relative to the ground [ft/s] (default the case's V0).
        wind : float
            The wind: a :class:`~aerotraj.models.Wind` (head- or tailwind only, constant), or
            a number, the headwind [ft/s] (against the shot positive, ``V_wx = −wind``).
        """
        data = self._data(height, speed, wind)
        return self.remembered(("max_range", *sorted(data.items())), lambda: self._maximum_range(data))

    def _maximum_range(self, data: dict) -> LaunchResult:
        solver = self.solver("max_range")
        flights = self.scan(data)
        if not flights:
            return LaunchResult(False, f"the target height {data['H']:.4g} ft is out of reach: no launch "
                                       f"from {SCAN_DEGREES[0]:g}° to {SCAN_DEGREES[-1]:g}° at "
                                       f"{data['V0']:.4g} ft/s comes down through it",
                                math.nan, math.nan, data["H"])
        for theta0, landing in sorted(flights, key=lambda f: -f[1])[:2]:   # the two longest flights
            sol = solver.solve(data, guess=self.simulated_guess(theta0, data))
            if converged(sol) and sol.variables["R"] >= landing * (1.0 - 1e-9):
                break
        else:
            theta0, landing = max(flights, key=lambda f: f[1])
            return LaunchResult(False, f"maximum range: the NLP did not converge ({failure(sol)}); the "
                                       f"longest flight scanned lands {convert(landing, 'ft', 'yd'):.2f} yd "
                                       f"downrange (θ0 = {math.degrees(theta0):.1f}°), a lower bound",
                                math.nan, math.nan, data["H"], solution=sol)
        result = self._answer(sol, data, sol.variables["R"], what="maximum range")
        return replace(result, max_range=(result.range, result.elevation)) if result.success else result

    def scan(self, data: dict) -> list[tuple[float, float]]:
        """``(θ0, landing range)`` [rad, ft] of the :meth:`flight` at each of :data:`SCAN_DEGREES`.

        Only flights that come down through the target height while moving downrange
        (``x_f`` increasing, so that the range-domain equations 7.3.37 hold) are kept.

        Parameters
        ----------
        data : dict
            ``H, V0, V_wx`` (see :meth:`elevation`).
        """
        out = []
        for degrees in SCAN_DEGREES:
            flight = self.flight(math.radians(degrees), data)
            if flight is not None and np.all(np.diff(flight["x_f"]) > 0):
                out.append((math.radians(degrees), float(flight["x_f"][-1])))
        return out

    def elevation(self, range: float, *, height: float = 0.0, speed: float | None = None, wind: "Wind | float" = 0.0,
                  arc: str = "low", solver: str | None = None) -> LaunchResult:
        """Launch elevation that puts the projectile at ``height`` at ``range``.

        The low arc is first solved directly from the reference shot of its mesh, then from
        the vacuum flight (starts computed from the arguments alone: the answer does not
        depend on earlier calls), then checked to lie on the low arc (raising the target
        raises θ0, ``dθ0/dH > 0``). Only when that fails, and always for the high arc, the maximum
        range and the envelope angle at ``range`` are computed (and cached) to bound
        the arc. A target is reported unreachable only when that is proven: beyond a
        converged maximum range, or above a converged envelope. A pre-check that does
        not converge vetoes nothing: the target is still attempted.

        Parameters
        ----------
        range : float
            Downrange distance of the target [ft], positive.
        height : float
            Target height above the launch point [ft].
        speed : float, optional
            Launch speed relative to the ground [ft/s].
        wind : float
            The wind: a :class:`~aerotraj.models.Wind` (head- or tailwind only, constant), or
            a number, the headwind [ft/s] (against the shot positive, ``V_wx = −wind``).
        arc : {"low", "high"}
            Below or above the launch angle whose flight reaches the highest point at
            ``range`` (:meth:`envelope`; on level ground both arcs also lie on either
            side of the angle of maximum range).
        solver : {"auto", "ipopt", "newton"}, optional
            Solver of the target NLP (default: the ``solver`` option of this object).

        Returns
        -------
        LaunchResult
            ``success=False`` with the maximum range and its angle when the target is
            beyond reach.
        """
        if arc not in ("low", "high"):
            raise ProblemError(f"arc must be 'low' or 'high', got {arc!r}")
        method = self._chosen(solver)
        if not (math.isfinite(range) and range > 0):
            raise ProblemError(f"range must be a positive distance, got {range} ft")
        data = self._data(height, speed, wind)
        self.target_intervals(range)                      # refuses a distance beyond the mesh rule's cap
        apex = data["V0"] ** 2 / (2.0 * self.case.g)
        if data["V_wx"] == 0.0 and data["H"] > apex:
            # in still air the aerodynamic force never adds energy (X u + Z w <= 0 for u > 0, 7.3.35), so no
            # flight rises above the vacuum apex V0²/2g: proven out of reach
            return LaunchResult(False, f"the target height {convert(data['H'], 'ft', 'in'):.4g} in is out of reach: "
                                       f"above the apex of a vertical launch in vacuum, V0²/2g = "
                                       f"{convert(apex, 'ft', 'in'):.4g} in, which drag only lowers",
                                math.nan, range, height)
        check_line_of_sight(range, data["H"], data["V_wx"] == 0.0)
        if arc == "low":
            direct = self._direct_low_arc(float(range), data, method)
            if direct is not None:
                return direct
        best = self.max_range(height=height, speed=speed, wind=wind)
        known = best.max_range if best.success else None
        if known is not None and range > known[0]:
            reach = (f"the maximum range {convert(known[0], 'ft', 'yd'):.2f} yd (reached at θ0 = "
                     f"{math.degrees(known[1]):.4f}°)")
            return LaunchResult(False, f"target at {convert(range, 'ft', 'yd'):.2f} yd is beyond {reach}",
                                math.nan, range, height, max_range=known)
        # the flight touching the envelope of all flights at `range` parts the arcs
        envelope = self.envelope(range, speed=speed, wind=wind)
        if envelope is not None and envelope[1] < data["H"] - 1e-9:
            return LaunchResult(False, f"target {convert(data['H'], 'ft', 'in'):.4g} in high at "
                                       f"{convert(range, 'ft', 'yd'):.2f} yd is out of reach, above the highest "
                                       f"point any launch reaches there, {convert(envelope[1], 'ft', 'in'):.4g} in "
                                       f"(at θ0 = {math.degrees(envelope[0]):.4f}°)", math.nan, range, height,
                                max_range=known)
        # without the envelope, the maximum-range angle parts the arcs only on level ground or below it (and
        # bounds the high arc's search from below); above it the low arc may lie above that angle
        separator = envelope[0] if envelope is not None else (
            known[1] if known is not None and (data["H"] <= 0.0 or arc == "high") else None)
        lo, hi = ELEVATION_LIMITS
        if separator is not None:
            lo, hi = (lo, separator) if arc == "low" else (separator, hi)
        if arc == "low":
            margin = 0.1 * (hi - lo) if separator is not None else math.radians(0.5)
            theta_g = self.vacuum_elevation(range, data["V0"], self.case.g, arc, data["H"])
            theta_g = min(max(theta_g, lo + margin), hi - margin)
            target = self.solver("target", self.target_intervals(range))
            guess = self.vacuum_guess(theta_g, data["V0"], -data["V_wx"])
        else:
            target = self.solver("target_time")
            guess = self.high_arc_guess(range, data, lo, hi)
            if guess is None:
                return LaunchResult(False, f"no high-arc flight comes down to the target height "
                                           f"{data['H']:.4g} ft", math.nan, range, height, max_range=known)
        sol = target.solve({**data, "R": float(range)}, guess=guess, bounds={"theta0": (lo, hi)}, solver=method)
        result = replace(self._answer(sol, data, float(range), what=f"{arc}-arc elevation"), max_range=known)
        if not result.success and known is None:
            result = replace(result, message=f"{result.message}; reachability is not proven either way (the "
                                             f"maximum-range check did not converge: {best.message})")
        if result.success and separator is None and self.on_low_arc(target, sol, {**data, "R": float(range)}) != (
                arc == "low"):
            result = replace(result, success=False, elevation=math.nan,
                             message=f"no {arc}-arc answer found: the solve converged to the other arc and the "
                                     f"maximum-range and envelope checks did not converge ({best.message})")
        return result

    def _direct_low_arc(self, R: float, data: dict, method: str) -> LaunchResult | None:
        """The low arc solved directly from the vacuum guess (:meth:`LaunchSolvers._direct_low`); None if not."""
        theta_v = self.vacuum_elevation(R, data["V0"], self.case.g, "low", data["H"])
        sol = self._direct_low(R, {**data, "R": R}, theta_v, method)
        if sol is None:
            return None
        return self._answer(sol, data, R, what="low-arc elevation")

    def range_guess(self, theta0: float, params: dict) -> dict:
        """The range-domain :meth:`vacuum_guess` at ``theta0`` for the NLP data ``params``.

        Parameters
        ----------
        theta0 : float
            Launch elevation [rad].
        params : dict
            ``V0`` launch speed, ``V_wx`` wind [ft/s].
        """
        return self.vacuum_guess(theta0, params["V0"], -params["V_wx"])

    def envelope(self, range: float, *, speed: float | None = None, wind: "Wind | float" = 0.0
                 ) -> tuple[float, float] | None:
        """``(θ0, height)`` of the highest point any launch reaches at ``range`` [rad, ft].

        The flight at that θ0 touches the envelope of all flights there: targets below
        it are reached by a low arc (smaller θ0) and a high arc (larger θ0). None if the
        NLP does not converge (near-vertical launches at very short range).

        Parameters
        ----------
        range : float
            Downrange distance [ft].
        speed, wind
            As for :meth:`elevation`.
        """
        data = self._data(0.0, speed, wind)
        solver = self.solver("max_height", self.target_intervals(range))
        theta_g = min(math.atan(data["V0"] ** 2 / (self.case.g * range)), math.radians(85.0))   # vacuum
        sol = solver.solve({**data, "R": float(range)}, guess=self.vacuum_guess(theta_g, data["V0"]))
        return (sol.variables["theta0"], -sol.final_state["z_f"]) if converged(sol) else None

    def resolve(self, range: float, *, start: LaunchResult, height: float = 0.0, speed: float | None = None,
                wind: "Wind | float" = 0.0, solver: str | None = None) -> LaunchResult:
        """Re-solve the target NLP of ``start`` from its solution (same mesh, θ0 within the limits).

        The parametric re-solve, warm only from what the caller passes: no rebuild, no
        maximum-range check, no arc check; use after :meth:`elevation` for nearby targets
        (the mesh stays that of ``start``).

        Parameters
        ----------
        range, height, speed, wind, solver
            As for :meth:`elevation`.
        start : LaunchResult
            A solved answer of this object's :meth:`elevation` to start from.
        """
        method = self._chosen(solver)
        if not isinstance(start, LaunchResult) or start.solution is None or not start.success:
            raise ProblemError("start must be a successful LaunchResult of elevation() to re-solve from")
        target = start.solution.solver
        data = self._data(height, speed, wind)
        sol = target.solve({**data, "R": float(range)}, start=start.solution, solver=method)
        return self._answer(sol, data, float(range), what="elevation")

    def _answer(self, sol: Solution, data: dict, R: float, what: str) -> LaunchResult:
        if not converged(sol):
            return LaunchResult(False, f"{what}: {failure(sol)}", math.nan, R, data["H"], solution=sol)
        end = sol.final
        note = self.incidence_note(float(np.max(np.abs(sol.values("alpha")))))
        return LaunchResult(True, f"{what}: {sol.message}{note}", sol.variables["theta0"], R, data["H"],
                            time_of_flight=end["t"], speed=end["V"], theta=end["theta"], alpha=end["alpha"],
                            solution=sol)


