"""Trim (issue 5, item 3): steady level flight, climbs, coordinated turns and sideslips of
the stability-derivative aircraft, within limits; sweeps, sensitivities, failures."""

import dataclasses
import math

import casadi as ca
import numpy as np
import pytest

import aerotraj
import navion_reference
from aerotraj import atmosphere, frames
from aerotraj.aero.aircraft_data import Limits, load_aircraft
from aerotraj.model import SingularityError
from aerotraj.models import ConstantMass, longitudinal_model
from aerotraj.aero.base import NoForces
from aerotraj.models.aircraft import aircraft_model
from aerotraj.trim import Climb, Level, Sideslip, TrimError, Turn, trim, trim_sweep

NAVION = load_aircraft("navion")
#: The file's limits without the thrust available (tests of the trim equations, not the engine)
FILE_LIMITS = NAVION.limits
DEG = math.pi / 180
G = NAVION.g


@pytest.fixture(scope="module")
def navion():
    return aircraft_model(NAVION)


def resultant_force_earth(model, point):
    """Aerodynamic force plus thrust in Earth axes, from the README formulas and the
    model's outputs (CL, CD, CY, q̄, T_x, α): independent of the trim equations."""
    o = point.outputs
    qS = o["qbar"] * NAVION.S
    a = o["alpha"]
    F_b = np.array([qS * (-o["CD"] * math.cos(a) + o["CL"] * math.sin(a)) + o["T_x"], qS * o["CY"],
                    qS * (-o["CD"] * math.sin(a) - o["CL"] * math.cos(a))])
    x = point.x
    return frames.body_to_earth(x["phi"], x["theta"], x["psi"]) @ F_b


def test_public_api():
    assert aerotraj.trim is trim and aerotraj.Level is Level and aerotraj.trim_sweep is trim_sweep


def test_navion_level_trim_at_v_ref_reproduces_the_reference(navion):
    """Data README, checked values: α = −0.0570°, δe = 0.0422°, T = 336.6 lbf; and the
    same trim solved by scipy from the README's force equations (navion_reference)."""
    point = trim(navion, Level(V=NAVION.V, h=NAVION.h))
    assert point.success and point.status == "converged", point.message
    assert point.max_residual < 1e-9
    assert round(point["alpha"] / DEG, 4) == -0.0570
    assert round(point["de"] / DEG, 4) == 0.0422
    assert round(point["T"], 1) == 336.6
    alpha, de, T = navion_reference.level_trim()
    assert point["alpha"] == pytest.approx(alpha, rel=1e-9)
    assert point["de"] == pytest.approx(de, rel=1e-9)
    assert point["T"] == pytest.approx(T, rel=1e-10)
    assert point["theta"] == pytest.approx(point["alpha"], abs=1e-14)       # level: θ = α
    assert abs(point["gamma"]) < 1e-14 and point["V"] == pytest.approx(NAVION.V, rel=1e-14)
    assert point["n"] == pytest.approx(1.0, abs=1e-12)
    for k in ("v", "p", "q", "r", "phi", "da", "dr", "beta"):
        assert abs(point[k]) < 1e-12, k
    assert max(abs(v) for k, v in navion.derivatives(point.x, point.u, point.p).items()
               if k in "uvwpqr") < 1e-9


def test_navion_roots_of_the_trimmed_model(navion):
    """Data README: the 12-state model trimmed level at V_ref and linearized exactly has
    these roots (1/s), to the printed digits. (AD Jacobian of the model's own right-hand side.)"""
    point = trim(navion, Level(NAVION.V, 0.0))
    A = np.asarray(ca.Function("A", [navion.x, navion.u, navion.p], [ca.jacobian(navion.rhs, navion.x)])(
        point.x_vector, point.u_vector, point.p_vector))
    eig = np.linalg.eigvals(A)
    for name, (re_text, im_text) in navion_reference.PRINTED_ROOTS.items():
        root = complex(float(re_text), float(im_text))
        navion_reference.assert_root_matches(name, eig[np.argmin(abs(eig - root))])


def test_quaternion_model_trims_to_the_same_point(navion):
    quat = aircraft_model(NAVION, attitude="quaternion")
    for cond in (Level(150.0, 0.0), Turn(176.0, 0.0, bank=40 * DEG), Sideslip(176.0, 0.0, beta=4 * DEG)):
        a, b = trim(navion, cond), trim(quat, cond)
        assert a.success and b.success and b.max_residual < 1e-9
        for k in ("de", "da", "dr", "T", "alpha", "beta", "phi", "theta", "psi_dot"):
            assert b[k] == pytest.approx(a[k], rel=1e-9, abs=1e-12), (cond, k)


@pytest.mark.parametrize("gamma_deg", [-3.0, 2.0, 8.0])
def test_climb_has_the_requested_flight_path_angle(navion, gamma_deg):
    # limits as in the file, without the thrust available (8° at 150 ft/s needs ~680 lbf > 462)
    point = trim(navion, Climb(V=150.0, h=0.0, gamma=gamma_deg * DEG), limits=navion.data.limits)
    assert point.success and point.max_residual < 1e-9
    assert point["gamma"] == pytest.approx(gamma_deg * DEG, abs=1e-12)      # model output, still air
    xdot = navion.derivatives(point.x, point.u, point.p)
    assert -xdot["z_f"] == pytest.approx(150.0 * math.sin(gamma_deg * DEG), rel=1e-11)   # climb rate
    # forces normal to the path balance W cos γ; along it, thrust − drag = W sin γ
    assert point["n"] == pytest.approx(math.cos(gamma_deg * DEG), rel=1e-11)
    F = resultant_force_earth(navion, point)
    np.testing.assert_allclose(F, [0.0, 0.0, -NAVION.W], atol=1e-8 * NAVION.W)


def test_coordinated_turns(navion):
    """n = 1/cos φ and ψ̇ = g tan φ / V (point mass), and exactly: the resultant force
    balances the weight and supplies m V ψ̇ toward the centre, with no side force."""
    V = 176.0
    # the Euler bank differs from the tilt of the resultant as the velocity is inclined to x_b
    # by α (which grows with the bank): 3e-5 at 30°, 3e-3 at 60° for the Navion
    for bank, textbook in ((15 * DEG, 1e-5), (30 * DEG, 1e-4), (-45 * DEG, 1e-3), (60 * DEG, 5e-3)):
        point = trim(navion, Turn(V, 0.0, bank=bank), limits=FILE_LIMITS)
        assert point.success and point.max_residual < 1e-9, point.message
        assert point["phi"] == pytest.approx(bank, abs=1e-13)
        rate = navion.derivatives(point.x, point.u, point.p)["psi"]           # 7.3.18 at the trim
        assert rate == pytest.approx(point.psi_dot, rel=1e-12)
        assert point.psi_dot == pytest.approx(G * math.tan(bank) / V, rel=textbook)
        assert point["n"] == pytest.approx(1 / math.cos(bank), rel=textbook)
        # exact: the tilt μ of the resultant satisfies both relations to rounding
        F = resultant_force_earth(navion, point)
        assert abs(point.outputs["CY"]) < 1e-12                              # slip ball centred
        assert F[2] == pytest.approx(-NAVION.W, rel=1e-11)
        horizontal = math.hypot(F[0], F[1])
        assert math.copysign(horizontal, bank) == pytest.approx(NAVION.mass * V * point.psi_dot, rel=1e-10)
        mu = math.atan(horizontal / NAVION.W)
        assert point["n"] == pytest.approx(1 / math.cos(mu), rel=1e-11)
        assert abs(point.psi_dot) == pytest.approx(G * math.tan(mu) / V, rel=1e-11)
        # and μ follows from the attitude: tan μ = S_φ C_θ / (a · y_b), a the horizontal
        # unit vector toward the centre (normal to the ground track), y_b the right wing
        R = frames.body_to_earth(point["phi"], point["theta"], 0.0)
        v_e = R @ [point["u"], point["v"], point["w"]]
        centre = np.array([-v_e[1], v_e[0], 0.0]) / math.hypot(v_e[0], v_e[1])
        tan_mu = math.sin(bank) * math.cos(point["theta"]) / (centre @ R[:, 1])
        assert point.psi_dot == pytest.approx(G * tan_mu / V, rel=1e-11)
        # the three ways of asking for the same turn give the same trim
        by_rate = trim(navion, Turn(V, 0.0, turn_rate=point.psi_dot), limits=FILE_LIMITS)
        by_n = trim(navion, Turn(V, 0.0, load_factor=point["n"]), limits=FILE_LIMITS)
        assert by_rate["phi"] == pytest.approx(bank, abs=1e-10)
        assert abs(by_n["phi"]) == pytest.approx(abs(bank), abs=1e-8)          # load factor: right turn


def test_steady_sideslip(navion):
    beta = 6 * DEG
    point = trim(navion, Sideslip(V=176.0, h=0.0, beta=beta))
    assert point.success and point.max_residual < 1e-9
    assert point["beta"] == pytest.approx(beta, abs=1e-13)
    assert abs(point["da"]) > 0.1 * DEG and abs(point["dr"]) > 1 * DEG         # cross controls
    # rudder into, bank against the slip's side force
    assert point["dr"] * beta > 0 and point["phi"] * beta > 0
    # moment balance of the README model: Cl = Cn = 0 with p = r = 0
    c = NAVION.coefficients
    Cl = c["Cl_beta"] * beta + c["Cl_da"] * point["da"] + c["Cl_dr"] * point["dr"]
    Cn = c["Cn_beta"] * beta + c["Cn_da"] * point["da"] + c["Cn_dr"] * point["dr"]
    assert abs(Cl) < 1e-12 and abs(Cn) < 1e-12
    assert point.psi_dot == 0.0 and abs(point["gamma"]) < 1e-13


def test_sweep_warm_starts_and_matches_cold_trims(navion):
    speeds = np.linspace(90.0, 260.0, 40)
    sweep = trim_sweep(navion, [Level(V, 0.0) for V in speeds], limits=FILE_LIMITS)
    assert sweep.success.all() and len(sweep) == 40
    np.testing.assert_array_equal(sweep.values("V"), speeds)
    warm = sum(pt.stats["iterations"] for pt in sweep)
    cold = [trim(navion, Level(V, 0.0), limits=FILE_LIMITS) for V in speeds]
    assert warm < sum(pt.stats["iterations"] for pt in cold)                   # neighbours help
    np.testing.assert_allclose(sweep.values("T"), [pt["T"] for pt in cold], rtol=1e-10)
    np.testing.assert_allclose(sweep.values("alpha"), [pt["alpha"] for pt in cold], atol=1e-12)
    alpha = sweep.values("alpha")
    assert np.all(np.diff(alpha) < 0)                                          # slower: higher α
    # the file's polar is linear in α (CD_alpha2 = 0): D ≈ q̄S (CD0 − CD_α CL0/CL_α) + W CD_α/CL_α
    # rises with speed, so the thrust does
    assert np.all(np.diff(sweep.values("T")) > 0)


def test_altitude_sweep_with_the_standard_atmosphere():
    atmo = aircraft_model(NAVION, density="atmosphere")
    heights = np.linspace(0.0, 15_000.0, 16)
    sweep = trim_sweep(atmo, [Level(150.0, h) for h in heights])
    assert sweep.success.all()
    np.testing.assert_array_equal(sweep.values("h"), heights)
    assert np.all(np.diff(sweep.values("alpha")) > 0)                         # thinner air: more α
    # at constant true airspeed the dynamic pressure falls with the density
    np.testing.assert_allclose(sweep.values("qbar"), 0.5 * atmosphere.density(heights, "english") * 150.0**2,
                               rtol=1e-12)
    cold = trim(atmo, Level(150.0, heights[7]))
    assert sweep[7]["T"] == pytest.approx(cold["T"], rel=1e-10)


def test_sensitivities_match_finite_differences_of_re_trims(navion):
    atmo = aircraft_model(NAVION, density="atmosphere")
    cases = [
        (navion, Level(150.0, 0.0), "V", 1e-3),
        (atmo, Level(150.0, 5000.0), "h", 1.0),
        (navion, Climb(150.0, 0.0, gamma=4 * DEG), "gamma", 1e-5),
        (navion, Turn(176.0, 0.0, bank=30 * DEG), "bank", 1e-5),
        (navion, Sideslip(176.0, 0.0, beta=3 * DEG), "beta", 1e-5),
        (navion, Level(150.0, 0.0), "W", 0.1),
    ]
    for model, cond, wrt, step in cases:
        point = trim(model, cond, limits=FILE_LIMITS)
        sens = point.sensitivity(wrt)
        if wrt in cond.given:
            def retrim(value):
                return trim(model, cond.replace(**{wrt: value}), guess=point, limits=FILE_LIMITS)
            base = getattr(cond, wrt)
        else:
            def retrim(value):
                return trim(model, cond, p={wrt: value}, guess=point, limits=FILE_LIMITS)
            base = point.p[wrt]
        plus, minus = retrim(base + step), retrim(base - step)
        for k in ("alpha", "theta", "phi", "de", "da", "dr", "T", "psi_dot", "n"):
            fd = (plus[k] - minus[k]) / (2 * step)
            assert sens[k] == pytest.approx(fd, rel=1e-5, abs=1e-9 * max(1.0, abs(point[k]) / step)), (cond, wrt, k)
    with pytest.raises(TrimError, match="sensitivity wrt 'gamma'"):
        trim(navion, Level(150.0, 0.0)).sensitivity("gamma")


def test_below_stall_speed_names_the_angle_of_attack_limit(navion):
    point = trim(navion, Level(60.0, 0.0))
    assert not point.success and point.status == "limited"
    assert point.limiting == ("alpha_max",)
    assert "angle of attack reaches its 20° limit" in point.message
    assert "minimum trim speed ≈" in point.message
    V_min = point.achievable.V
    assert f"{V_min:.4g} ft/s" in point.message
    assert point["alpha"] == pytest.approx(NAVION.limits.alpha_max, abs=1e-9)
    # the figure is the boundary: just above it trims within the limits, just below not
    above, below = trim(navion, Level(V_min * 1.001, 0.0)), trim(navion, Level(V_min * 0.999, 0.0))
    assert above.success and above["alpha"] < NAVION.limits.alpha_max
    assert not below.success and below.achievable.V == pytest.approx(V_min, rel=1e-7)


def test_thrust_limits(navion):
    # a descent steeper than the glide needs negative thrust
    point = trim(navion, Climb(176.0, 0.0, gamma=-20 * DEG))
    assert point.status == "limited" and point.limiting == ("T_min",)
    assert "thrust would have to be negative" in point.message and "steepest achievable descent" in point.message
    glide = point.achievable.gamma
    assert abs(point["T"]) < 1e-6 * NAVION.W
    # gliding: the best figure is the idle-thrust glide, lift/drag = 1/tan(-γ)
    o = point.outputs
    assert -math.tan(glide) == pytest.approx(o["CD"] / o["CL"], rel=1e-7)
    assert trim(navion, Climb(176.0, 0.0, gamma=glide + 0.01 * DEG)).success
    # a maximum thrust caps the level speed
    capped = Limits(T_max=500.0)
    fast = trim(navion, Level(300.0, 0.0), limits=capped)
    assert not fast.success and fast.limiting == ("T_max",)
    assert "T_max = 500 lbf" in fast.message and "maximum trim speed ≈" in fast.message
    assert fast["T"] == pytest.approx(500.0, rel=1e-8)
    assert trim(navion, Level(fast.achievable.V * 0.999, 0.0), limits=capped).success
    # and a steep climb at that thrust
    steep = trim(navion, Climb(150.0, 0.0, gamma=20 * DEG), limits=capped)
    assert steep.limiting == ("T_max",) and "steepest achievable climb" in steep.message
    assert 0 < steep.achievable.gamma < 20 * DEG


def test_control_limits_from_the_data_file(navion):
    narrow = dataclasses.replace(NAVION, limits=Limits(de_max=5 * DEG, dr_max=2 * DEG))
    model = aircraft_model(narrow)
    slow = trim(model, Level(110.0, 0.0))                      # limits come with the model
    assert slow.limiting == ("de_max",) and "elevator reaches its ±5° limit" in slow.message
    assert abs(slow["de"]) == pytest.approx(5 * DEG, abs=1e-9)
    slip = trim(model, Sideslip(176.0, 0.0, beta=8 * DEG))
    assert slip.limiting == ("dr_max",) and "largest achievable sideslip" in slip.message
    assert 0 < slip.achievable.beta < 8 * DEG
    # the same conditions trim with the default limits
    assert trim(navion, Level(110.0, 0.0)).success and trim(navion, Sideslip(176.0, 0.0, beta=8 * DEG)).success
    turn = trim(model, Turn(176.0, 0.0, bank=75 * DEG))
    assert not turn.success and "largest achievable bank angle" in turn.message


def test_atmosphere_density_at_altitude(navion):
    atmo = aircraft_model(NAVION, density="atmosphere")
    h = 10_000.0
    point = trim(atmo, Level(176.0, h))
    assert point.success and point.max_residual < 1e-9 and point["h"] == h
    rho = atmosphere.density(h, "english")
    assert point["rho"] == pytest.approx(rho, rel=1e-12)
    same = trim(navion, Level(176.0, h), p={"rho": rho})
    for k in ("alpha", "de", "T", "theta"):
        assert point[k] == pytest.approx(same[k], rel=1e-10, abs=1e-13), k
    assert point["alpha"] > trim(atmo, Level(176.0, 0.0))["alpha"]           # thinner air: higher α
    with pytest.raises(SingularityError, match="US Standard Atmosphere"):
        trim(atmo, Level(176.0, 400_000.0))


def test_si_units_trim_is_the_same_airplane():
    FT, SLUG, LBF = atmosphere.FT, atmosphere.SLUG, atmosphere.LBF
    n = NAVION
    si = dataclasses.replace(n, units="si", g=n.g * FT, S=n.S * FT**2, b=n.b * FT, cbar=n.cbar * FT,
                             W=n.W * LBF, Ixx=n.Ixx * SLUG * FT**2, Iyy=n.Iyy * SLUG * FT**2,
                             Izz=n.Izz * SLUG * FT**2, Ixz=0.0, V=n.V * FT, rho=n.rho * SLUG / FT**3,
                             performance=dataclasses.replace(n.performance, T_max=n.performance.T_max * LBF))
    point = trim(aircraft_model(si), Level(si.V, 0.0))
    assert point.success
    assert point["T"] / LBF == pytest.approx(navion_reference.level_trim()[2], rel=1e-9)
    assert round(point["alpha"] / DEG, 4) == -0.0570


def test_bad_requests_name_the_field(navion):
    with pytest.raises(TrimError, match=r"Level\.V must be a positive airspeed"):
        Level(V=-5.0, h=0.0)
    with pytest.raises(TrimError, match=r"Climb\.gamma = 30 rad .*±90°; .*30° would be 0.523599 rad"):
        Climb(V=150.0, h=0.0, gamma=30.0)
    with pytest.raises(TrimError, match="exactly one of bank, turn_rate, load_factor; got bank, turn_rate"):
        Turn(V=150.0, h=0.0, bank=0.3, turn_rate=0.1)
    with pytest.raises(TrimError, match="load_factor must exceed 1"):
        Turn(V=150.0, h=0.0, load_factor=0.8)
    with pytest.raises(TrimError, match=r"Level\.h must be a number"):
        Level(V=150.0, h="sea level")
    with pytest.raises(TrimError, match="guess: unknown name 'alfa'"):
        trim(navion, Level(150.0, 0.0), guess={"alfa": 0.1})
    with pytest.raises(TrimError, match="condition must be Level, Climb, Turn, Sideslip or PullUp"):
        trim(navion, {"V": 150.0})
    with pytest.raises(TrimError, match="12-state Euler or 13-state quaternion"):
        trim(longitudinal_model(NoForces(), ConstantMass(W=1.0, Iyy=1.0)), Level(150.0, 0.0))
    with pytest.raises(ValueError, match="unknown parameter 'Wt'"):
        trim(navion, Level(150.0, 0.0), p={"Wt": 2000.0})


def test_guess_by_name_and_to_dict(navion):
    point = trim(navion, Level(120.0, 0.0), guess={"alpha": 0.05, "T": 300.0})
    assert point.success
    d = point.to_dict()
    assert d["condition"] == {"type": "Level", "V": 120.0, "h": 0.0} and d["success"] is True
    assert set(d["x"]) == set(navion.state_names) and d["max_residual"] < 1e-9
