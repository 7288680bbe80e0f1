"""Where to aim in three dimensions: elevation and azimuth that hit a target in a wind vector.

The six-degree-of-freedom arrow (:func:`~aerotraj.models.projectile6dof_model`) flies
in a :class:`~aerotraj.models.Wind`; the target lies ``range`` downrange (x_f),
``crossrange`` to the right (y_f) and ``height`` above the launch point. The arrow is
axisymmetric and the ground level, so only the wind distinguishes directions: each
question is posed in the **target frame**, x_f along the target's bearing
``χ = atan2(crossrange, range)``, with the wind vector turned by −χ::

    V'_wx = cos χ V_wx + sin χ V_wy,     V'_wy = −sin χ V_wx + cos χ V_wy

and the aim azimuth is ``ψ0 = χ + ψ0'``. In the target frame, with downrange distance as
the independent variable (7.3.37–7.3.39, span ``0 → D``, ``D`` the horizontal distance
to the target), the launch state of 7.3.36 generalised
(:func:`~aerotraj.models.launch_state_6dof`) and the final conditions
``y_f(D) = 0``, ``z_f(D) = −H`` make a square NLP in (θ0, ψ0'): solved by Newton on the
collocation equations, warm from the last answer of the same configuration. The low arc
is told from the high one by ``dθ0/dH > 0``; the high arc, which comes down steeply, is
solved in the time domain with a free final time (as in :mod:`.planar`), from the planar
high arc in the wind component along the bearing. The maximum range along a bearing
maximises ``D`` subject to the same final conditions; a target is reported unreachable
only beyond a converged maximum range.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field, replace

import numpy as np

from ..models.projectile import ARROW_7_3_4, ProjectileCase
from ..models.projectile6dof import launch_state_6dof, projectile6dof_model
from ..models.wind import Wind
from ..ocp import OptimalControlProblem, ProblemError, Solution
from ..units import convert
from .base import ELEVATION_LIMITS, LaunchSolvers, check_line_of_sight, check_wind, converged, failure, record
from .planar import ProjectileLaunch

__all__ = ["Launch3D", "AimResult"]

#: Bounds of the azimuth relative to the target's bearing [rad] (a wind may need a large lead).
AZIMUTH_LIMITS = (math.radians(-60.0), math.radians(60.0))
#: Sparse linear solver of the Newton steps: CSparse's LU, about twice as fast as QR on these NLPs.
LINEAR_SOLVER = "csparse"


@dataclass(frozen=True)
class AimResult:
    """Answer of a 3-D aiming problem (radians and feet; convert at the edges).

    Attributes
    ----------
    success : bool
        A valid answer was found.
    message : str
        What happened; for an unreachable target, the maximum range along its bearing.
    elevation, azimuth : float
        Launch elevation θ0 and azimuth ψ0 (from downrange toward the right) [rad]; NaN
        on failure.
    range, crossrange, height : float
        The target: downrange, to the right, above the launch point [ft].
    time_of_flight : float
        [s].
    speed : float
        Airspeed at the target [ft/s].
    solution : Solution or None
        The collocation solution, in the target frame.
    max_range : tuple of float or None
        ``(distance [ft], elevation [rad], azimuth [rad])`` of the maximum range along the
        target's bearing, when it was computed.
    """

    success: bool
    message: str
    elevation: float
    azimuth: float
    range: float
    crossrange: float
    height: float
    time_of_flight: float = math.nan
    speed: float = math.nan
    solution: Solution | None = field(default=None, repr=False)
    max_range: tuple | None = None

    @property
    def bearing(self) -> float:
        """Bearing of the target, ``atan2(crossrange, range)`` [rad]."""
        return math.atan2(self.crossrange, self.range)

    @property
    def distance(self) -> float:
        """Horizontal distance of the target [ft]."""
        return math.hypot(self.range, self.crossrange)

    def track(self, points: int = 201) -> dict:
        """The flight in the frame of the shot (x_f downrange, y_f right): ``t, x_f, y_f, h`` arrays.

        Parameters
        ----------
        points : int
            Samples along the flight.
        """
        if self.solution is None:
            raise ValueError("no flight to show: " + self.message)
        traj = self.solution.resample(points)
        x = np.asarray(traj["x_f"])
        y = np.asarray(traj["y_f"]) if "y_f" in traj else np.zeros_like(x)   # a vertical-plane answer
        c, s = math.cos(self.bearing), math.sin(self.bearing)
        return {"t": np.asarray(traj["t"]), "x_f": c * x - s * y, "y_f": s * x + c * y,
                "h": -np.asarray(traj["z_f"])}

    def miss(self) -> dict:
        """Re-simulated miss at the target distance (CVODES, see Solution.verify): ``{"crossrange", "height"}`` [ft]."""
        if self.solution is None:
            raise ValueError("no solution to verify: " + self.message)
        res = self.solution.verify().final_residuals
        return {k: res[k] for k in ("crossrange", "height") if k in res}

    def record(self, drift: float) -> dict:
        """The answer as a JSON record: the keys of :meth:`LaunchResult.record` and the 3-D ones.

        ``azimuth_deg``, ``drift_in`` (the drift if aimed straight, right positive) and
        ``crossrange_miss_in`` (the re-simulated answer's offset to the right of the
        target).

        Parameters
        ----------
        drift : float
            Crossrange drift [ft] of the same launch aimed straight at the target
            (:meth:`Launch3D.drift`).
        """
        miss = self.miss() if self.success else {"height": math.nan, "crossrange": math.nan}
        end = self.solution.final if self.success else {}
        out = record(self, -miss["height"], end.get("theta", math.nan), end.get("alpha", math.nan))
        number = [None if not math.isfinite(v) else float(v) for v in (
            math.degrees(self.azimuth), convert(drift, "ft", "in"), convert(miss.get("crossrange", 0.0), "ft", "in"))]
        out.update(zip(("azimuth_deg", "drift_in", "crossrange_miss_in"), number))
        return out


class Launch3D(LaunchSolvers):
    """Elevation and azimuth of the 6-DOF arrow for targets in a wind: one configuration, many targets.

    The configuration (projectile, launch speed, wind) is prepared once: the model and
    the NLPs are built on first use and every later target is a warm re-solve.

    Parameters
    ----------
    case : ProjectileCase
        The projectile (default the arrow of Example 7.3.4); its V0 is the default speed.
    wind : Wind, optional
        The wind (default still air). Its profile is part of the model; the vector may be
        changed per call.
    speed : float, optional
        Launch speed relative to the ground [ft/s] (default ``case.V0``).
    intervals, degree, points
        Collocation mesh per 100 yd of the range-domain NLPs (as :class:`ProjectileLaunch`).
    time_intervals : int
        Intervals of the time-domain (high-arc) NLP.
    solver : {"auto", "ipopt", "newton"}
        Solver of the square target NLPs (``"auto"``: Newton, Ipopt if it fails).
    """

    def __init__(self, case: ProjectileCase = ARROW_7_3_4, *, wind: Wind | None = None,
                 speed: float | None = None, intervals: int = 6, degree: int = 5, points: str = "legendre",
                 time_intervals: int = 60, solver: str = "auto"):
        super().__init__(intervals=intervals, degree=degree, points=points, time_intervals=time_intervals,
                         solver=solver, build_options={"linear_solver": LINEAR_SOLVER})
        if wind is not None and not isinstance(wind, Wind):
            raise ProblemError(f"wind must be an aerotraj.models.Wind (e.g. Wind(cross=5.0)), got "
                               f"{type(wind).__name__} {wind!r}")
        self.case = case
        self.wind = wind or Wind()
        self.speed = float(case.V0 if speed is None else speed)
        if not (math.isfinite(self.speed) and self.speed > 0):
            raise ProblemError(f"speed must be a positive launch speed [ft/s], got {speed}")
        self.time_model = projectile6dof_model(case, wind=Wind(profile=self.wind.profile,
                                                               exponent=self.wind.exponent,
                                                               reference_height=self.wind.reference_height,
                                                               launch_height=self.wind.launch_height))
        self.model = self.time_model.with_independent("x_f")
        self._planar: ProjectileLaunch | None = None

    def configured(self, *, speed: float | None = None, wind: Wind | None = None) -> "Launch3D":
        """The same projectile, model and built NLPs for another launch speed or wind vector.

        The NLPs take the speed and the wind as parameters, so a new configuration costs
        no rebuild.

        Parameters
        ----------
        speed : float, optional
            Launch speed relative to the ground [ft/s] (default this configuration's).
        wind : Wind, optional
            Wind vector with this configuration's profile (default this one's).
        """
        self._check_profile(wind)
        other = copy.copy(self)
        other.speed = self.speed if speed is None else float(speed)
        if not (math.isfinite(other.speed) and other.speed > 0):
            raise ProblemError(f"speed must be a positive launch speed [ft/s], got {speed}")
        other.wind = wind or self.wind
        other._remembered = {}
        return other

    # -- the problem statement ----------------------------------------------------------------
    LEVEL = ("y_f",)

    def initial_states(self, ocp: OptimalControlProblem, theta0, V0, time_domain: bool) -> dict:
        """The 6-DOF launch state (:func:`~aerotraj.models.launch_state_6dof`) in the target frame.

        Adds the decision ``psi0``, the launch azimuth relative to the target's bearing.

        Parameters
        ----------
        ocp : OptimalControlProblem
            The statement being written.
        theta0, V0 : SX
            Its launch elevation and speed.
        time_domain : bool
            Time (``x_f`` a state) or range (``t`` a state) independent.
        """
        psi0 = ocp.variable("psi0", guess=0.0, lower=AZIMUTH_LIMITS[0], upper=AZIMUTH_LIMITS[1], unit="rad",
                            description="launch azimuth relative to the target's bearing")
        f0 = self.wind.factor(0.0)
        x0 = launch_state_6dof(V0, theta0, psi0, tuple(f0 * ocp[n] for n in ("V_wx", "V_wy", "V_wz")))
        if time_domain:
            return x0
        x0.pop("x_f")
        return {**x0, "t": 0.0}

    # -- data and guesses ------------------------------------------------------------------
    def _data(self, range, crossrange, height, wind):
        for name, val in (("range", range), ("crossrange", crossrange), ("height", height)):
            if not math.isfinite(val):
                raise ProblemError(f"{name} must be finite, got {val} ft")
        D = math.hypot(range, crossrange)
        if not D > 0:
            raise ProblemError(f"the target must lie at a positive horizontal distance: range {range} ft, "
                               f"crossrange {crossrange} ft")
        chi = math.atan2(crossrange, range)
        V_wx, V_wy, V_wz = (wind or self.wind).vector
        c, s = math.cos(chi), math.sin(chi)
        data = {"D": D, "H": float(height), "V0": self.speed,
                "V_wx": c * V_wx + s * V_wy, "V_wy": -s * V_wx + c * V_wy, "V_wz": V_wz}
        check_wind(self.speed, (data["V_wx"], data["V_wy"], data["V_wz"]))
        return data, chi

    def vacuum_guess(self, theta0: float, D: float, speed: float | None = None) -> dict:
        """Range-domain guess: the vacuum flight at ``theta0`` along the bearing (7.3.36, no drag).

        Parameters
        ----------
        theta0 : float
            Launch elevation [rad].
        D : float
            Horizontal distance [ft].
        speed : float, optional
            Launch speed [ft/s] (default this configuration's).
        """
        V0, g = (self.speed if speed is None else speed), self.case.g
        vx, vz = V0 * math.cos(theta0), V0 * math.sin(theta0)

        def path(s):
            return np.arctan2(vz - g * s / vx, vx)

        return {"theta0": theta0, "psi0": 0.0, "u": lambda s: np.hypot(vx, vz - g * s / vx),
                "v": 0.0, "w": 0.0, "p": 0.0, "q": 0.0, "r": 0.0, "t": lambda s: s / vx, "y_f": 0.0,
                "z_f": lambda s: -vz * s / vx + 0.5 * g * (s / vx) ** 2,
                "e0": lambda s: np.cos(path(s) / 2), "ex": 0.0, "ey": lambda s: np.sin(path(s) / 2), "ez": 0.0}

    def planar(self) -> ProjectileLaunch:
        """The vertical-plane launch problems of the same projectile (guesses for the high arc)."""
        if self._planar is None:
            self._planar = ProjectileLaunch(self.case)
        return self._planar

    # -- answers ---------------------------------------------------------------------------
    def aim(self, range: float, crossrange: float = 0.0, height: float = 0.0, *, arc: str = "low",
            wind: Wind | None = None) -> AimResult:
        """Elevation and azimuth that put the arrow on the target.

        Parameters
        ----------
        range : float
            Downrange distance of the target [ft].
        crossrange : float
            Distance of the target to the right of the downrange axis [ft].
        height : float
            Target height above the launch point [ft].
        arc : {"low", "high"}
            Low or high arc.
        wind : Wind, optional
            Another wind vector of the same profile for this target (default the
            configuration's).

        Returns
        -------
        AimResult
            ``success=False`` with the maximum range along the bearing when the target is
            proven beyond reach.
        """
        if arc not in ("low", "high"):
            raise ProblemError(f"arc must be 'low' or 'high', got {arc!r}")
        self._check_profile(wind)
        data, chi = self._data(range, crossrange, height, wind)
        self.target_intervals(data["D"])                  # refuses a distance beyond the mesh rule's cap
        check_line_of_sight(data["D"], data["H"], not any(data[n] for n in ("V_wx", "V_wy", "V_wz")))
        target = (float(range), float(crossrange), float(height))
        if self._in_plane(data):
            return self._planar_aim(data, chi, target, arc)
        if arc == "low":
            direct = self._direct_low(data, chi, target)
            if direct is not None:
                return direct
        best = self.max_range(chi, height=height, wind=wind)
        known = best.max_range if best.success else None
        if known is not None and data["D"] > known[0]:
            return AimResult(False, f"target at {convert(data['D'], 'ft', 'yd'):.2f} yd is beyond the maximum "
                                    f"range along its bearing, {convert(known[0], 'ft', 'yd'):.2f} yd (θ0 = "
                                    f"{math.degrees(known[1]):.4f}°, ψ0 = {math.degrees(known[2]):.4f}°)",
                             math.nan, math.nan, *target, max_range=known)
        if arc == "low":
            # on level ground or below it the low arc lies below the maximum-range angle; above it, it may
            # not (the envelope parts the arcs there), so the bound is dropped and the arc checked instead
            hi = known[1] if known is not None and data["H"] <= 0.0 else ELEVATION_LIMITS[1]
            nlp = self.solver("target", self.target_intervals(data["D"]))
            theta_g = self.vacuum_elevation(data["D"], self.speed, self.case.g, "low", data["H"])
            theta_g = min(theta_g, 0.9 * hi)
            sol = nlp.solve(data, guess=self.vacuum_guess(theta_g, data["D"]),
                            bounds={"theta0": (ELEVATION_LIMITS[0], hi)}, solver="ipopt")
            if converged(sol) and hi == ELEVATION_LIMITS[1] and not self.on_low_arc(nlp, sol, data):
                return AimResult(False, "no low-arc answer found: the solve converged to the high arc",
                                 math.nan, math.nan, *target, max_range=known)
        else:
            sol = self._high_arc(data, known)
            if sol is None:
                return AimResult(False, "no high-arc flight of the planar model comes down to the target height "
                                        "to start from", math.nan, math.nan, *target, max_range=known)
        result = replace(self._answer(sol, data, chi, target, f"{arc}-arc aim"), max_range=known)
        if not result.success and known is None:
            result = replace(result, message=f"{result.message}; reachability is not proven either way (the "
                                             f"maximum-range check did not converge: {best.message})")
        return result

    def _in_plane(self, data: dict) -> bool:
        """No wind across the bearing or vertical, constant profile: the flight stays in the vertical plane."""
        return self.wind.profile == "constant" and data["V_wy"] == 0.0 and data["V_wz"] == 0.0

    def _planar_aim(self, data: dict, chi: float, target: tuple, arc: str) -> AimResult:
        """In the vertical plane the 6-DOF equations are exactly 7.3.35: the planar answer, aimed at the bearing."""
        along = Wind.from_vector(data["V_wx"])
        res = self.planar().elevation(data["D"], height=data["H"], speed=self.speed, wind=along, arc=arc,
                                      solver=self.default_solver)
        known = None if res.max_range is None else (*res.max_range, chi)
        return AimResult(res.success, res.message, res.elevation, chi if res.success else math.nan, *target,
                         time_of_flight=res.time_of_flight, speed=res.speed, solution=res.solution, max_range=known)

    def _check_profile(self, wind: Wind | None) -> None:
        if wind is not None and (wind.profile, wind.exponent, wind.reference_height, wind.launch_height) != (
                self.wind.profile, self.wind.exponent, self.wind.reference_height, self.wind.launch_height):
            raise ProblemError("wind: a per-call wind must have the configuration's profile (only the vector "
                               "may change); make another Launch3D for another profile")

    def _direct_low(self, data: dict, chi: float, target: tuple) -> AimResult | None:
        theta_v = self.vacuum_elevation(data["D"], self.speed, self.case.g, "low", data["H"])
        sol = super()._direct_low(data["D"], data, theta_v, self.default_solver)
        return None if sol is None else self._answer(sol, data, chi, target, "low-arc aim")

    def range_guess(self, theta0: float, params: dict) -> dict:
        """The range-domain :meth:`vacuum_guess` at ``theta0`` for the NLP data ``params``.

        Parameters
        ----------
        theta0 : float
            Launch elevation [rad].
        params : dict
            ``D`` the horizontal distance [ft].
        """
        return self.vacuum_guess(theta0, params["D"], params["V0"])

    def _high_arc(self, data: dict, known) -> Solution | None:
        """The time-domain high arc, from the planar high arc in the wind along the bearing."""
        along = Wind.from_vector(data["V_wx"])
        planar = self.planar().elevation(data["D"], height=data["H"], speed=self.speed, wind=along, arc="high")
        if not planar.success:
            return None
        traj = planar.solution.resample(self._time_mesh["intervals"] * 4 + 1)
        t = np.asarray(traj.grid)
        half = np.asarray(traj["theta"]) / 2
        guess = {"theta0": planar.elevation, "psi0": 0.0, "T": planar.time_of_flight,
                 "e0": (t, np.cos(half)), "ey": (t, np.sin(half)), "ex": 0.0, "ez": 0.0,
                 "v": 0.0, "p": 0.0, "r": 0.0, "y_f": 0.0}
        for n in ("u", "w", "q", "x_f", "z_f"):
            guess[n] = (t, np.asarray(traj[n]))
        guess = {k: (lambda s, v=v: np.interp(s, *v)) if isinstance(v, tuple) else v for k, v in guess.items()}
        lo = known[1] if known is not None else 0.0
        return self.solver("target_time").solve(data, guess=guess, bounds={"theta0": (lo, ELEVATION_LIMITS[1])},
                                                solver="ipopt")

    def max_range(self, bearing: float = 0.0, *, height: float = 0.0, wind: Wind | None = None) -> AimResult:
        """The farthest point reached along a bearing, at a height: elevation, azimuth, distance.

        Parameters
        ----------
        bearing : float
            Direction from downrange toward the right [rad].
        height : float
            Height of the landing point above the launch point [ft].
        wind : Wind, optional
            Another wind vector of the same profile (default the configuration's).
        """
        self._check_profile(wind)
        c, s = math.cos(bearing), math.sin(bearing)
        data, chi = self._data(c, s, height, wind)
        data.pop("D")
        return self.remembered(("max_range", chi, *sorted(data.items())),
                               lambda: self._maximum_range(data, chi, float(height)))

    def _maximum_range(self, data: dict, chi: float, height: float) -> AimResult:
        c, s = math.cos(chi), math.sin(chi)
        planar = self.planar().max_range(height=height, speed=self.speed, wind=Wind.from_vector(data["V_wx"]))
        target = (math.nan, math.nan, float(height))
        if not planar.success:
            return AimResult(False, f"maximum range: no start from the planar problem ({planar.message})",
                             math.nan, math.nan, *target)
        if self._in_plane(data):                            # exactly the planar problem (7.3.35)
            R = planar.range
            return AimResult(True, planar.message, planar.elevation, chi, R * c, R * s, float(height),
                             time_of_flight=planar.time_of_flight, speed=planar.speed, solution=planar.solution,
                             max_range=(R, planar.elevation, chi))
        nlp = self.solver("max_range")
        D_g = planar.range
        traj = planar.solution.resample(101)
        x, th = np.asarray(traj.grid), np.asarray(traj["theta"])
        guess = {"theta0": planar.elevation, "psi0": 0.0, "D": D_g, "ex": 0.0, "ez": 0.0, "v": 0.0, "p": 0.0,
                 "r": 0.0, "y_f": 0.0,
                 "e0": lambda q: np.interp(q, x, np.cos(th / 2)), "ey": lambda q: np.interp(q, x, np.sin(th / 2))}
        for n in ("u", "w", "q", "t", "z_f"):
            guess[n] = (lambda q, y=np.asarray(traj[n]): np.interp(q, x, y))
        sol = nlp.solve(data, guess=guess)
        if not converged(sol):
            return AimResult(False, f"maximum range: {failure(sol)}", math.nan, math.nan, *target, solution=sol)
        D = sol.variables["D"]
        res = self._answer(sol, {**data, "D": D}, chi, (D * c, D * s, float(height)), "maximum range")
        return replace(res, max_range=(D, res.elevation, res.azimuth))

    def _answer(self, sol: Solution, data: dict, chi: float, target: tuple, what: str) -> AimResult:
        if not converged(sol):
            return AimResult(False, f"{what}: {failure(sol)}", math.nan, math.nan, *target, solution=sol)
        end = sol.final
        note = self.incidence_note(float(np.max(np.hypot(sol.values("alpha"), sol.values("beta")))))
        return AimResult(True, f"{what}: {sol.message}{note}", sol.variables["theta0"],
                         chi + sol.variables["psi0"], *target, time_of_flight=end["t"], speed=end["V"],
                         solution=sol)

    def drift(self, result: AimResult, *, wind: Wind | None = None) -> float:
        """Crossrange drift [ft] of the shot aimed straight at the target (ψ0 = bearing).

        The 6-DOF flight at the answer's elevation and the target's bearing is integrated
        (CVODES) to the target's distance along the bearing; the drift is its offset to
        the right of the bearing there (downwind for a crosswind from the left).

        Parameters
        ----------
        result : AimResult
            A successful :meth:`aim` answer.
        wind : Wind, optional
            The wind of that answer, if not the configuration's.
        """
        from ..simulate import Stop, simulate

        if not result.success:
            raise ProblemError(f"drift needs a successful aim: {result.message}")
        self._check_profile(wind)
        data, _ = self._data(result.range, result.crossrange, result.height, wind)
        x0 = launch_state_6dof(self.speed, result.elevation, 0.0, np.asarray(
            [data["V_wx"], data["V_wy"], data["V_wz"]]) * self.wind.factor(0.0))
        p = {n: data[n] for n in ("V_wx", "V_wy", "V_wz")}
        flight = simulate(self.time_model, x0, p=p, span=10.0 * result.time_of_flight,
                          stop=Stop("x_f", data["D"]), grid=3, rtol=1e-10, atol=1e-10)
        return float(flight.final["y_f"])
