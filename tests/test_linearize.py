"""Exact linearization (aerotraj.linearize) on the core models: AD Jacobians against
central finite differences and against the closed-form Jacobian of 7.3.35, the 7.5
decoupling at a symmetric trim, subsystems, symbolic Jacobians, and bad input."""

import math

import casadi as ca
import numpy as np
import pytest

from aerotraj import frames, linearize
from aerotraj.aero.base import ForceModel
from aerotraj.linearize import LinearModel, central_differences
from aerotraj.model import ModelInputError, SingularityError, Var
from aerotraj.models import ARROW_7_3_4, ConstantMass, euler_model, quaternion_model

MASS = ConstantMass(W=2750.0, Ixx=1048.0, Iyy=3000.0, Izz=3530.0, Ixz=60.0)
V_TRIM = 176.0


class Trainer(ForceModel):
    """A symmetric airplane with thrust and downwash lag (the α̇ terms of 7.5.5)."""

    name = "trainer"
    controls = (Var("de", "rad", "elevator"), Var("da", "rad", "aileron"), Var("dr", "rad", "rudder"),
                Var("T", "lbf", "thrust"))
    parameters = (Var("rho", "slug/ft^3", "density", 0.002378),)
    sideslip = "experimental"

    def __call__(self, s):
        S, b, c = 184.0, 33.4, 5.7
        qbar = 0.5 * s.p["rho"] * s.V**2
        ph, qh, rh = (s.x[k] * L / (2 * s.V) for k, L in (("p", b), ("q", c), ("r", b)))
        adh = s.alpha_dot * c / (2 * s.V)
        de, da, dr = s.u["de"], s.u["da"], s.u["dr"]
        CL = 0.41 + 4.44 * s.alpha + 1.7 * adh + 3.8 * qh + 0.355 * de
        CD = 0.05 + 0.33 * s.alpha + 0.5 * s.alpha**2
        Cm = -0.683 * s.alpha - 4.36 * adh - 9.96 * qh - 0.923 * de
        CY = -0.564 * s.beta + 0.157 * dr
        Cl = -0.074 * s.beta - 0.41 * ph + 0.107 * rh - 0.134 * da + 0.107 * dr
        Cn = 0.071 * s.beta - 0.0575 * ph - 0.125 * rh - 0.0035 * da - 0.072 * dr
        X = qbar * S * (-CD * ca.cos(s.alpha) + CL * ca.sin(s.alpha)) + s.u["T"]
        Z = qbar * S * (-CD * ca.sin(s.alpha) - CL * ca.cos(s.alpha))
        return ca.vertcat(X, qbar * S * CY, Z), ca.vertcat(qbar * S * b * Cl, qbar * S * c * Cm, qbar * S * b * Cn)


@pytest.fixture(scope="module")
def euler():
    return euler_model(Trainer(), MASS)


def level_trim(model):
    """Steady level flight at V_TRIM: unknowns w, theta, de, T (v = p = r = phi = psi = 0)."""
    z = ca.SX.sym("z", 4)
    w, theta, de, T = z[0], z[1], z[2], z[3]
    u = ca.sqrt(V_TRIM**2 - w**2)
    x = ca.vertcat(u, 0, w, 0, 0, 0, 0, 0, 0, 0, theta, 0)
    xdot = model.f(x, ca.vertcat(de, 0, 0, T), model.parameter_vector())
    res = ca.vertcat(xdot[0], xdot[2], xdot[4], xdot[8])          # u̇, ẇ, q̇, ż_f
    solve = ca.rootfinder("trim", "newton", ca.Function("r", [z], [res]), {"abstol": 1e-13})
    zs = np.asarray(solve([0.0, 0.0, 0.0, 300.0])).ravel()
    xs = dict(zip(model.state_names, np.asarray(ca.Function("x", [z], [x])(zs)).ravel()))
    return xs, {"de": zs[2], "da": 0.0, "dr": 0.0, "T": zs[3]}


@pytest.fixture(scope="module")
def trimmed(euler):
    x, u = level_trim(euler)
    return linearize(euler, x=x, u=u, outputs=["V", "alpha", "beta", "gamma", "theta", "de"])


def random_point(rng):
    return dict(u=rng.uniform(120, 200), v=rng.uniform(-15, 15), w=rng.uniform(-10, 25),
                p=rng.uniform(-0.6, 0.6), q=rng.uniform(-0.4, 0.4), r=rng.uniform(-0.4, 0.4),
                x_f=rng.uniform(-1e3, 1e3), y_f=rng.uniform(-1e3, 1e3), z_f=rng.uniform(-3e3, 0),
                phi=rng.uniform(-1.0, 1.0), theta=rng.uniform(-1.0, 1.0), psi=rng.uniform(-3, 3))


def random_controls(rng):
    return dict(de=rng.uniform(-0.2, 0.2), da=rng.uniform(-0.2, 0.2), dr=rng.uniform(-0.2, 0.2),
                T=rng.uniform(0, 800))


def assert_jacobians_agree(lin, A_fd, B_fd):
    scale = max(np.abs(lin.A).max(), np.abs(lin.B).max())
    np.testing.assert_allclose(lin.A, A_fd, rtol=1e-6, atol=1e-7 * scale)
    np.testing.assert_allclose(lin.B, B_fd, rtol=1e-6, atol=1e-7 * scale)


def test_ad_jacobians_match_central_differences_at_random_points(euler):
    rng = np.random.default_rng(11)
    for _ in range(5):
        x, u = random_point(rng), random_controls(rng)
        lin = linearize(euler, x=x, u=u)
        assert_jacobians_agree(lin, *central_differences(euler, x=x, u=u))
        assert np.count_nonzero(lin.A) > 60          # the point exercises the coupled terms


def test_ad_jacobians_match_central_differences_for_the_quaternion_model():
    model = quaternion_model(Trainer(), MASS)
    rng = np.random.default_rng(5)
    for _ in range(3):
        x = random_point(rng)
        e = frames.euler_to_quaternion(x.pop("phi"), x.pop("theta"), x.pop("psi"))
        x.update(zip(("e0", "ex", "ey", "ez"), np.asarray(e, dtype=float).ravel()))
        u = random_controls(rng)
        assert_jacobians_agree(linearize(model, x=x, u=u), *central_differences(model, x=x, u=u))


def test_projectile_jacobian_is_the_closed_form_derivative_of_7_3_35():
    case = ARROW_7_3_4
    model = case.model()
    u, w, q, theta = 205.0, 1.5, 0.02, 0.07          # a point in the Example 7.3.4 flight
    x = dict(u=u, w=w, q=q, x_f=120.0, z_f=-3.0, theta=theta)
    lin = linearize(model, x=x)
    K0, K1, K2, K3, K4, g = case.K0, case.K1, case.K2, case.K3, case.K4, case.g
    C, S = math.cos(theta), math.sin(theta)
    A = np.array([                                     # states u w q x_f z_f theta
        [-2 * K0 * u, -2 * K1 * w - q, -w, 0, 0, -g * C],
        [-K2 * w + q, -K2 * u, u, 0, 0, -g * S],
        [-K3 * w - K4 * q, -K3 * u, -K4 * u, 0, 0, 0],
        [C, S, 0, 0, 0, -u * S + w * C],
        [-S, C, 0, 0, 0, -u * C - w * S],
        [0, 0, 1, 0, 0, 0]])
    np.testing.assert_allclose(lin.A, A, rtol=1e-13, atol=1e-15)
    assert lin.B.shape == (6, 0) and lin.input_names == ()
    np.testing.assert_allclose(lin.xdot0, np.asarray(model.f(lin.x0, [], lin.p0)).ravel(), rtol=1e-15)


def test_level_trim_decouples_longitudinal_and_lateral_7_5(trimmed):
    assert np.abs(trimmed.xdot0[[0, 1, 2, 3, 4, 5, 8, 9, 10, 11]]).max() < 1e-9      # a trim
    blocks = trimmed.cross_coupling()
    assert set(blocks) == {"A_lon_lat", "A_lat_lon", "B_lon_lat", "B_lat_lon"}
    assert blocks["A_lon_lat"].shape == (6, 6) and blocks["B_lat_lon"].shape == (6, 2)
    for name, block in blocks.items():
        assert np.abs(block).max() <= 1e-12, name
    # and the decoupled subsets carry every eigenvalue of the full model
    both = np.concatenate([trimmed.longitudinal().eigenvalues(), trimmed.lateral().eigenvalues()])
    np.testing.assert_allclose(np.sort_complex(both), np.sort_complex(trimmed.eigenvalues()), atol=1e-12)


def test_a_banked_point_couples_the_subsets(euler):
    x, u = level_trim(euler)
    lin = linearize(euler, x=dict(x, phi=0.3, v=5.0), u=u)
    assert max(np.abs(b).max() for b in lin.cross_coupling().values()) > 1e-3


def test_longitudinal_and_lateral_subsets_follow_7_5(trimmed):
    lon, lat = trimmed.longitudinal(), trimmed.lateral()
    assert lon.state_names == ("u", "w", "q", "x_f", "z_f", "theta") and lon.input_names == ("de", "T")
    assert lat.state_names == ("v", "p", "r", "y_f", "phi", "psi") and lat.input_names == ("da", "dr")
    i = [trimmed.state_names.index(n) for n in lon.state_names]
    np.testing.assert_array_equal(lon.A, trimmed.A[np.ix_(i, i)])
    assert lon.state_units == ("ft/s", "ft/s", "rad/s", "ft", "ft", "rad")
    # outputs follow the subset they depend on
    assert set(lon.output_names) == {"V", "alpha", "gamma", "theta", "de"}
    assert lat.output_names == ("beta",)
    # the symbolic Jacobians of a subsystem are its blocks, as functions of the full x, u, p
    A_sym = np.asarray(lon.A_fn(trimmed.x0, trimmed.u0, trimmed.p0))
    np.testing.assert_allclose(A_sym, lon.A, rtol=1e-14, atol=1e-14)
    B_sym = np.asarray(lat.B_fn(trimmed.x0, trimmed.u0, trimmed.p0))
    np.testing.assert_allclose(B_sym, lat.B, rtol=1e-14, atol=1e-14)


def test_output_matrices_are_the_derivatives_of_the_outputs(trimmed):
    C, D = trimmed.C, trimmed.D
    names = trimmed.output_names
    # α = atan2(w, u): ∂α/∂w = u/V², ∂α/∂u = −w/V²; an output equal to a control has D = 1
    u0, w0 = trimmed.x0[0], trimmed.x0[2]
    assert C[names.index("alpha"), 2] == pytest.approx(u0 / V_TRIM**2, rel=1e-12)
    assert C[names.index("alpha"), 0] == pytest.approx(-w0 / V_TRIM**2, rel=1e-12)
    assert D[names.index("de")].tolist() == [1.0, 0.0, 0.0, 0.0]
    assert C[names.index("theta")].tolist() == [0.0] * 10 + [1.0, 0.0]
    assert trimmed.output_units == ("ft/s", "rad", "rad", "rad", "rad", "rad")


def test_default_outputs_are_the_states(euler):
    x, u = level_trim(euler)
    lin = linearize(euler, x=x, u=u)
    assert lin.output_names == lin.state_names
    np.testing.assert_array_equal(lin.C, np.eye(12))
    np.testing.assert_array_equal(lin.D, np.zeros((12, 4)))


def test_symbolic_jacobians_evaluate_anywhere_like_linearize(euler):
    rng = np.random.default_rng(2)
    ref = linearize(euler, x=random_point(rng), u=random_controls(rng))
    x, u = random_point(rng), random_controls(rng)
    other = linearize(euler, x=x, u=u)
    xv, uv = euler.state_vector(x), euler.control_vector(u)
    np.testing.assert_array_equal(np.asarray(ref.A_fn(xv, uv, ref.p0)), other.A)
    np.testing.assert_array_equal(np.asarray(ref.B_fn(xv, uv, ref.p0)), other.B)


def test_trim_point_object_is_accepted_and_checked(euler):
    x, u = level_trim(euler)

    class Point:                                       # the shape of an aerotraj.trim result
        def __init__(self, success=True):
            self.x, self.u, self.p, self.model = x, u, None, euler
            self.success, self.message = success, "converged" if success else "max iterations"

    a = linearize(euler, Point())
    b = linearize(Point())                             # the point knows its model
    np.testing.assert_array_equal(a.A, b.A)
    assert a.operating_point["u"]["T"] == pytest.approx(u["T"])
    with pytest.raises(ModelInputError, match="did not converge \\(max iterations\\)"):
        linearize(euler, Point(success=False))
    with pytest.raises(ModelInputError, match="not both"):
        linearize(euler, Point(), x=x)
    quat = quaternion_model(Trainer(), MASS)
    with pytest.raises(ModelInputError, match="linearize the model that was trimmed"):
        linearize(quat, Point())


def test_bad_input_names_the_field(euler):
    x, u = level_trim(euler)
    with pytest.raises(ModelInputError, match="'Vel' is not a state, control or output"):
        linearize(euler, x=x, u=u, outputs=["Vel"])
    with pytest.raises(ModelInputError, match="state 'theta'"):
        linearize(euler, x={k: v for k, v in x.items() if k != "theta"}, u=u)
    with pytest.raises(ModelInputError, match="no operating point"):
        linearize(euler)
    with pytest.raises(SingularityError, match="gimbal lock"):
        linearize(euler, x=dict(x, theta=math.pi / 2), u=u)
    quat = linearize(quaternion_model(Trainer(), MASS),
                     x=dict(u=176.0, v=0, w=0, p=0, q=0, r=0, x_f=0, y_f=0, z_f=0, e0=1, ex=0, ey=0, ez=0),
                     u=u)
    with pytest.raises(ModelInputError, match="has no theta"):
        quat.longitudinal()
    with pytest.raises(ModelInputError, match="unknown state 'theta'"):
        quat.subsystem(["u", "theta"])


def test_linear_model_is_immutable_and_checks_shapes(trimmed):
    with pytest.raises(ValueError):
        trimmed.A[0, 0] = 1.0
    with pytest.raises(ValueError, match="LinearModel.A has shape"):
        LinearModel(A=np.eye(2), B=np.zeros((3, 0)), C=np.zeros((0, 3)), D=np.zeros((0, 0)),
                    state_names=("a", "b", "c"), input_names=(), output_names=(), state_units=("",) * 3,
                    input_units=(), output_units=(), x0=np.zeros(3), u0=[], p0=[], parameter_names=(),
                    parameter_units=(), xdot0=np.zeros(3))


def test_modes_of_the_trainer_are_named_and_complete(trimmed):
    modes = trimmed.modes()
    names = [m.name for m in modes]
    assert set(names) == {"short period", "phugoid", "roll", "spiral", "Dutch roll", "heading",
                          "position x_f", "position y_f", "position z_f"}
    # the named modes sit where their type says: short period faster than phugoid, roll than spiral
    m = {x.name: x for x in modes}
    assert m["short period"].wn > 5 * m["phugoid"].wn and m["roll"].wn > 50 * m["spiral"].wn
    assert m["short period"].oscillatory and m["Dutch roll"].oscillatory and not m["roll"].oscillatory
    assert m["heading"].generalized and not m["position x_f"].generalized
    count = sum(len(x.eigenvalues) for x in modes)
    assert count == trimmed.nx
    for x in modes:                                    # modal quantities from the eigenvalue
        lam = x.eigenvalue
        if x.kind != "neutral":
            assert x.wn == pytest.approx(abs(lam)) and x.zeta == pytest.approx(-lam.real / abs(lam))
            assert x.time_to_half == pytest.approx(math.log(2) / -lam.real)
        if x.oscillatory:
            assert x.period == pytest.approx(2 * math.pi / lam.imag)
        if not x.generalized:
            v = x.eigenvector
            np.testing.assert_allclose(trimmed.A @ v, lam * v, atol=1e-9 * np.abs(trimmed.A).max())


def test_quaternion_model_has_the_same_modes_plus_the_constraint_mode(euler, trimmed):
    x, u = level_trim(euler)
    e = np.asarray(frames.euler_to_quaternion(0.0, x["theta"], 0.0), dtype=float).ravel()
    xq = {k: v for k, v in x.items() if k not in ("phi", "theta", "psi")}
    xq.update(zip(("e0", "ex", "ey", "ez"), e))
    for gain in (1.0, 0.0):
        quat = quaternion_model(Trainer(), MASS, normalisation_gain=gain)
        modes = {m.name: m for m in linearize(quat, x=xq, u=u).modes()}
        euler_modes = {m.name: m for m in trimmed.modes()}
        assert set(modes) == set(euler_modes) | {"quaternion norm (constraint)"}
        for name, m in euler_modes.items():
            assert modes[name].eigenvalue == pytest.approx(m.eigenvalue, rel=1e-9, abs=1e-12), name
        assert modes["quaternion norm (constraint)"].eigenvalue == pytest.approx(-2 * gain, abs=1e-12)


def test_central_differences_have_second_order_error(euler):
    rng = np.random.default_rng(4)
    x, u = random_point(rng), random_controls(rng)
    exact = linearize(euler, x=x, u=u).A
    err = [np.abs(central_differences(euler, x=x, u=u, rel_step=h)[0] - exact).max() for h in (1e-2, 5e-3)]
    assert 3.5 < err[0] / err[1] < 4.5


# -- the Navion of shared/data/aircraft (aircraft model + trim) --------------------------------

#: Roots of navion.json trimmed level at V_ref with constant density (data README, "Checked values").
NAVION_ROOTS = {"short period": -2.4972 + 2.5568j, "phugoid": -0.016734 + 0.21388j, "roll": -8.4367 + 0j,
                "spiral": -0.0083575 + 0j, "Dutch roll": -0.48590 + 2.3470j}


@pytest.fixture(scope="module")
def navion_trim():
    from aerotraj.models.aircraft import aircraft_model
    from aerotraj.trim import Level, trim
    model = aircraft_model("navion")
    point = trim(model, Level(V=model.data.V, h=0.0))
    assert point.success, point.message
    return point


@pytest.fixture(scope="module")
def navion_lin(navion_trim):
    return linearize(navion_trim.model, navion_trim, outputs=["V", "alpha", "beta", "gamma", "n"])


def test_navion_roots_match_the_data_readme_to_its_printed_digits(navion_lin):
    import navion_reference

    modes = {m.name: m for m in navion_lin.modes()}
    assert set(modes) == set(NAVION_ROOTS) | {"heading", "position x_f", "position y_f", "position z_f"}
    for name in NAVION_ROOTS:
        navion_reference.assert_root_matches(name, modes[name].eigenvalue)
    # and the five named modes carry the ten non-zero eigenvalues; the other two are zero
    assert sum(len(modes[n].eigenvalues) for n in NAVION_ROOTS) == 8
    assert all(modes[n].eigenvalue == 0 for n in modes if n not in NAVION_ROOTS)


def test_navion_level_trim_has_no_longitudinal_lateral_coupling(navion_lin):
    for name, block in navion_lin.cross_coupling().items():
        assert np.abs(block).max() <= 1e-12, name
    lon = {m.name for m in navion_lin.longitudinal().modes()}
    lat = {m.name for m in navion_lin.lateral().modes()}
    assert {"short period", "phugoid"} <= lon and {"roll", "spiral", "Dutch roll"} <= lat


def test_navion_ad_jacobians_match_central_differences(navion_lin, navion_trim):
    assert_jacobians_agree(navion_lin, *central_differences(navion_trim.model, navion_trim))


def _simulate(model, x0, pieces, p, t_grid):
    """CVODES on the nonlinear model, controls constant on each piece [(t_end, u), ...]."""
    x_sym, u_sym = model.x, model.u
    out, t0, x = [], 0.0, np.asarray(x0, dtype=float)
    for t_end, u in pieces:
        grid = [t for t in t_grid if t0 < t <= t_end + 1e-12]
        dae = {"x": x_sym, "p": ca.vertcat(u_sym, model.p), "ode": model.rhs}
        F = ca.integrator("F", "cvodes", dae, t0, grid, {"abstol": 1e-12, "reltol": 1e-12})
        xs = np.asarray(F(x0=x, p=np.r_[u, p])["xf"])
        out.append(xs.T)
        x, t0 = xs[:, -1], t_end
    return np.vstack([np.asarray(x0)[None, :]] + out)


def _linear_response(lin, pieces, t_grid):
    """Δẋ = xdot0 + A Δx + B Δu exactly (matrix exponential), Δu constant on each piece."""
    from scipy.linalg import expm
    n, m = lin.nx, lin.nu
    dx, out, t_prev = np.zeros(n), [np.zeros(n)], 0.0
    for t in t_grid[1:]:
        du = next(u for t_end, u in pieces if t <= t_end + 1e-12) - lin.u0
        M = np.zeros((n + m + 1, n + m + 1))
        M[:n, :n], M[:n, n:n + m], M[:n, -1] = lin.A, lin.B, lin.xdot0
        E = expm(M * (t - t_prev))
        dx = E[:n, :n] @ dx + E[:n, n:n + m] @ du + E[:n, -1]
        out.append(dx)
        t_prev = t
    return lin.x0 + np.array(out)


def test_elevator_pulse_response_matches_the_linear_model_to_second_order(navion_trim, navion_lin):
    model, lin = navion_trim.model, navion_lin
    t_grid = np.linspace(0.0, 8.0, 81)
    i_de = lin.input_names.index("de")
    keep = [lin.state_names.index(n) for n in ("u", "w", "q", "z_f", "theta")]
    errors, scale = [], None
    for size in (0.02, 0.01):                             # elevator pulse [rad] held for 1 s
        pulse = lin.u0.copy()
        pulse[i_de] += size
        pieces = [(1.0, pulse), (8.0, lin.u0)]
        nonlinear = _simulate(model, lin.x0, pieces, lin.p0, t_grid)
        linear = _linear_response(lin, pieces, t_grid)
        if scale is None:                                 # the size of the larger pulse's response
            scale = np.abs(linear - _linear_response(lin, [(8.0, lin.u0)], t_grid))[:, keep].max(axis=0)
        errors.append((np.abs(nonlinear - linear)[:, keep].max(axis=0) / scale).max())
    assert errors[0] < 0.05                               # the linear model is a good model ...
    assert 3.5 < errors[0] / errors[1] < 4.5              # ... and its error is second order in the pulse


def test_navion_quaternion_model_has_the_same_roots_and_a_constraint_mode(navion_lin):
    from aerotraj.models.aircraft import aircraft_model
    from aerotraj.trim import Level, trim
    model = aircraft_model("navion", attitude="quaternion")
    point = trim(model, Level(V=model.data.V, h=0.0))
    modes = {m.name: m for m in linearize(model, point).modes()}
    euler = {m.name: m for m in navion_lin.modes()}
    assert set(modes) == set(euler) | {"quaternion norm (constraint)"}
    for name in NAVION_ROOTS:
        assert modes[name].eigenvalue == pytest.approx(euler[name].eigenvalue, rel=1e-9)
    assert modes["quaternion norm (constraint)"].eigenvalue == pytest.approx(-2.0)


def test_with_the_atmosphere_z_f_is_no_longer_neutral(navion_lin):
    from aerotraj.models.aircraft import aircraft_model
    from aerotraj.trim import Level, trim
    model = aircraft_model("navion", density="atmosphere")
    lin = linearize(model, trim(model, Level(V=176.0, h=5000.0)))
    z = lin.state_names.index("z_f")
    assert np.abs(lin.A[:, z]).max() > 1e-6 and not np.any(navion_lin.A[:, z])
    modes = {m.name: m for m in lin.modes()}
    # constant thrust and speed-independent coefficients: flight at the same dynamic pressure is a
    # trim at every height, so the height mode is neutral, but its shape carries the speed change
    height = modes["height"]
    assert height.eigenvalue == 0 and "position z_f" not in modes
    shape = height.shape
    rho = lambda h: float(np.asarray(model.evaluate_outputs(  # noqa: E731
        dict(lin.operating_point["x"], z_f=-h), lin.operating_point["u"])["rho"]))
    drho_dh = (rho(5001.0) - rho(4999.0)) / 2.0
    # q̄ = ½ρV² constant: ΔV/V = −Δρ/(2ρ), with Δh = −Δz_f
    assert (shape["u"] / shape["z_f"]).real == pytest.approx(176.0 * drho_dh / (2 * rho(5000.0)), rel=1e-3)


def test_constant_power_with_the_atmosphere_has_a_slow_real_height_root():
    import dataclasses

    from aerotraj.aero.aircraft_data import load_aircraft
    from aerotraj.models.aircraft import aircraft_model
    from aerotraj.trim import Level, trim
    data = dataclasses.replace(load_aircraft("navion"), thrust_speed_exponent=-1.0)    # T_x ∝ 1/V
    model = aircraft_model(data, density="atmosphere")
    lin = linearize(model, trim(model, Level(V=176.0, h=5000.0)))
    modes = {m.name: m for m in lin.modes()}
    assert set(modes) == set(NAVION_ROOTS) | {"height", "heading", "position x_f", "position y_f"}
    height = modes["height"]
    assert height.kind == "aperiodic" and height.stable
    assert height.wn < 0.01 * modes["phugoid"].wn
    # the height root is the one the z_f coupling adds: without the z_f row and column it is gone
    keep = [i for i, n in enumerate(lin.state_names) if n not in ("x_f", "y_f", "z_f")]
    reduced = np.linalg.eigvals(lin.A[np.ix_(keep, keep)])
    assert np.abs(reduced - height.eigenvalue).min() > 0.5 * height.wn
