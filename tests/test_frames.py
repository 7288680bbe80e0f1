"""Tests for aerotraj.frames: Phillips 7.1 (aerodynamic angles) and 7.3 (attitude)."""

import inspect
import math

import casadi as ca
import numpy as np
import pytest
from numpy.testing import assert_allclose

from aerotraj import frames as F

deg = np.radians
HALF_PI = math.pi / 2
RNG_SEED = 7


# --------------------------------------------------------------------------------------
# Worked examples, to the digits the book prints
# --------------------------------------------------------------------------------------

def test_example_7_1_1_analytic_sideslip_velocity():
    # Example 7.1.1: V = 1000 ft/s, alpha = 30 deg, beta_a = 20 deg.
    u, v, w = F.body_velocity(1000.0, deg(30.0), deg(20.0), sideslip="analytic")
    assert (round(u, 2), round(v, 2), round(w, 2)) == (825.96, 300.63, 476.87)


def test_example_7_1_2_experimental_sideslip_velocity():
    # Example 7.1.2: V = 1000 ft/s, alpha = 30 deg, beta_e = 20 deg.
    u, v, w = F.body_velocity(1000.0, deg(30.0), deg(20.0), sideslip="experimental")
    assert (round(u, 2), round(v, 2), round(w, 2)) == (813.80, 342.02, 469.85)


@pytest.mark.parametrize("alpha_deg, beta_e_deg, beta_a_deg, dCn_dbeta_a, digits", [
    (12.0, 8.0, 8.2, 0.245, 3),   # Example 7.1.3
    (40.0, 30.0, 37.0, 0.225, 3),  # Example 7.1.4 (book: "about 0.225")
])
def test_examples_7_1_3_and_7_1_4_sideslip_conversion(alpha_deg, beta_e_deg, beta_a_deg,
                                                      dCn_dbeta_a, digits):
    alpha, beta_e = deg(alpha_deg), deg(beta_e_deg)
    beta_a = F.sideslip_analytic(beta_e, alpha)
    assert round(math.degrees(beta_a), 1) == beta_a_deg
    dCn = F.sideslip_derivative_analytic(0.250, alpha, beta_a)
    assert round(dCn, digits) == dCn_dbeta_a
    # 7.1.20 written in beta_e gives the same answer the other way round.
    assert F.sideslip_derivative_experimental(dCn, alpha, beta_e) == pytest.approx(0.250)


def test_symmetric_velocity_angles():
    # Section 7.1: u = v = w gives alpha = 45, beta_a = 45, beta_e = 35.26 deg.
    V, alpha, beta_a = F.aero_angles(1.0, 1.0, 1.0, sideslip="analytic")
    _, alpha_e, beta_e = F.aero_angles(1.0, 1.0, 1.0, sideslip="experimental")
    assert V == pytest.approx(math.sqrt(3.0))
    assert round(math.degrees(alpha), 2) == 45.00 and alpha_e == alpha
    assert round(math.degrees(beta_a), 2) == 45.00
    assert round(math.degrees(beta_e), 2) == 35.26


def test_large_alpha_sideslip_difference():
    # Section 7.1: at alpha = 80 deg, beta_e = 30 deg corresponds to beta_a of about 73 deg.
    beta_a = F.sideslip_analytic(deg(30.0), deg(80.0))
    assert round(math.degrees(beta_a)) == 73
    # Same through the velocity vector.
    uvw = F.body_velocity(100.0, deg(80.0), deg(30.0), sideslip="experimental")
    assert F.aero_angles(*uvw)[2] == pytest.approx(beta_a, abs=1e-12)


def test_example_7_3_2_earth_velocity():
    # Example 7.3.2: the rocket of Example 7.1.1 with phi = 40, theta = 20, psi = 70 deg.
    R = F.body_to_earth(deg(40.0), deg(20.0), deg(70.0))
    # The matrix the book prints, to its six decimals.
    assert_allclose(R, [[0.321394, -0.644654, 0.693633],
                        [0.883022, 0.468591, 0.026356],
                        [-0.342020, 0.604023, 0.719846]], atol=5e-7)
    v_e = R @ np.array([825.96, 300.63, 476.87])
    assert tuple(np.round(v_e, 2)) == (402.43, 882.78, 242.37)
    assert round(float(np.linalg.norm(v_e)), 2) == 1000.00
    # Chained from the unrounded Example 7.1.1 velocities: the book's figures to within
    # the rounding of its intermediate (u, v, w) (unrounded, v_e_z = 242.3625).
    v_b = np.array(F.body_velocity(1000.0, deg(30.0), deg(20.0)))
    assert_allclose(R @ v_b, [402.43, 882.78, 242.37], atol=1e-2)
    assert np.linalg.norm(R @ v_b) == pytest.approx(1000.0, rel=1e-14)


# --------------------------------------------------------------------------------------
# 7.1 round trips and consistency
# --------------------------------------------------------------------------------------

NEAR = HALF_PI - 1e-6
ANALYTIC_PAIRS = [  # (alpha, beta_a), both within ±90 deg (u > 0) or both beyond (u < 0)
    (deg(30.0), deg(20.0)), (-deg(15.0), deg(70.0)), (0.0, 0.0), (deg(-60), deg(-45)),
    (NEAR, deg(20.0)), (-NEAR, deg(-35.0)), (deg(10.0), NEAR), (deg(50.0), -NEAR),
    (NEAR, NEAR), (-NEAR, NEAR), (0.0, HALF_PI),
    (deg(120.0), deg(150.0)), (deg(-135.0), deg(-100.0)), (deg(179.0), deg(-170.0)),
]
EXPERIMENTAL_PAIRS = [  # (alpha, beta_e): any alpha, |beta_e| <= 90 deg
    (deg(30.0), deg(20.0)), (-deg(15.0), deg(70.0)), (0.0, 0.0), (deg(-60), deg(-45)),
    (NEAR, deg(20.0)), (-NEAR, deg(-35.0)), (deg(10.0), NEAR), (deg(50.0), -NEAR),
    (NEAR, NEAR), (deg(135.0), deg(40.0)), (deg(-170.0), deg(-10.0)),
]


@pytest.mark.parametrize("sideslip, pairs", [("analytic", ANALYTIC_PAIRS),
                                              ("experimental", EXPERIMENTAL_PAIRS)])
def test_angles_velocity_round_trip(sideslip, pairs):
    for alpha, beta in pairs:
        uvw = F.body_velocity(250.0, alpha, beta, sideslip=sideslip)
        V, a, b = F.aero_angles(*uvw, sideslip=sideslip)
        assert (V, a, b) == pytest.approx((250.0, alpha, beta), rel=1e-12, abs=1e-9), \
            (sideslip, math.degrees(alpha), math.degrees(beta))


@pytest.mark.parametrize("sideslip", ["analytic", "experimental"])
def test_velocity_angles_round_trip_random_directions(sideslip):
    rng = np.random.default_rng(RNG_SEED)
    uvw = rng.normal(size=(3, 200)) * 300.0   # includes u < 0 and every octant
    # Columns whose angles lie about 1e-6 rad from 90 deg (u or v or w tiny).
    uvw[:, :4] = np.array([[3e-6, -2e-6, 5.0, -4e-6], [3.0, 1e-6, -4.0, 2.0],
                           [-2.0, 5.0, 4e-6, 3.0]])
    angles = F.aero_angles(*uvw, sideslip=sideslip)
    # Angles within d of 90 deg carry a relative rounding error of about 1e-16/d into
    # their cosines: 1e-10 here.
    assert_allclose(F.body_velocity(*angles, sideslip=sideslip), uvw, rtol=1e-9, atol=1e-9)


def test_sideslip_conversions_agree_with_velocity_definitions():
    rng = np.random.default_rng(RNG_SEED + 1)
    u, v, w = rng.normal(size=(3, 200))
    _, alpha, beta_a = F.aero_angles(u, v, w, sideslip="analytic")
    _, _, beta_e = F.aero_angles(u, v, w, sideslip="experimental")
    assert_allclose(F.sideslip_analytic(beta_e, alpha), beta_a, atol=1e-12)
    assert_allclose(F.sideslip_experimental(beta_a, alpha), beta_e, atol=1e-12)
    # 7.1.16 itself where it is defined: tan beta_a = tan beta_e / cos alpha.
    assert_allclose(np.tan(beta_a) * np.cos(alpha), np.tan(beta_e), rtol=1e-9)


def test_sideslip_conversion_near_and_at_90_deg():
    assert F.sideslip_analytic(deg(30.0), HALF_PI) == pytest.approx(HALF_PI)
    assert F.sideslip_analytic(-deg(30.0), HALF_PI) == pytest.approx(-HALF_PI)
    assert F.sideslip_experimental(HALF_PI, deg(40.0)) == pytest.approx(HALF_PI)
    for alpha, beta_e in [(NEAR, 0.3), (-NEAR, -1.2), (0.4, NEAR), (-0.4, -NEAR)]:
        beta_a = F.sideslip_analytic(beta_e, alpha)
        assert F.sideslip_experimental(beta_a, alpha) == pytest.approx(beta_e, abs=1e-10)


def test_sideslip_derivative_conversions():
    rng = np.random.default_rng(RNG_SEED + 2)
    alpha = rng.uniform(-1.4, 1.4, 50)
    beta_e = rng.uniform(-1.4, 1.4, 50)
    beta_a = F.sideslip_analytic(beta_e, alpha)

    def C(b_e):  # any smooth coefficient as a function of the experimental sideslip
        return 0.25 * np.sin(b_e) + 0.1 * b_e ** 3

    def dC(b_e):
        return 0.25 * np.cos(b_e) + 0.3 * b_e ** 2

    # 7.1.19 against a central difference of C(beta_e(beta_a)) at constant alpha (7.1.16).
    h = 1e-6
    numeric = (C(F.sideslip_experimental(beta_a + h, alpha))
               - C(F.sideslip_experimental(beta_a - h, alpha))) / (2 * h)
    dC_dbeta_a = F.sideslip_derivative_analytic(dC(beta_e), alpha, beta_a)
    assert_allclose(dC_dbeta_a, numeric, rtol=1e-7, atol=1e-9)
    # 7.1.20 against a central difference in beta_e of the same C written over beta_a.
    def C_of_beta_a(b_a):
        return C(F.sideslip_experimental(b_a, alpha))
    numeric_e = (C_of_beta_a(F.sideslip_analytic(beta_e + h, alpha))
                 - C_of_beta_a(F.sideslip_analytic(beta_e - h, alpha))) / (2 * h)
    assert_allclose(F.sideslip_derivative_experimental(dC_dbeta_a, alpha, beta_e),
                    numeric_e, rtol=1e-7, atol=1e-9)
    # Mutual inverses.
    assert_allclose(F.sideslip_derivative_experimental(dC_dbeta_a, alpha, beta_e),
                    dC(beta_e), rtol=1e-12)


# --------------------------------------------------------------------------------------
# 7.3 Euler angles
# --------------------------------------------------------------------------------------

def random_attitudes(n, seed=RNG_SEED + 3):
    rng = np.random.default_rng(seed)
    return (rng.uniform(-math.pi, math.pi, n), rng.uniform(-1.5, 1.5, n),
            rng.uniform(0.0, 2 * math.pi, n))


def test_dcm_orthonormal_and_transpose():
    phi, theta, psi = random_attitudes(100)
    R = F.body_to_earth(phi, theta, psi)
    assert R.shape == (3, 3, 100)
    Rt = np.moveaxis(R, -1, 0)                       # (n, 3, 3)
    assert_allclose(Rt @ np.swapaxes(Rt, 1, 2), np.broadcast_to(np.eye(3), Rt.shape),
                    atol=1e-14)
    assert_allclose(np.linalg.det(Rt), 1.0, atol=1e-14)
    assert_allclose(F.earth_to_body(phi, theta, psi), np.swapaxes(R, 0, 1), atol=0)


@pytest.mark.parametrize("angles, body_axis, earth", [
    ((0.0, 0.0, HALF_PI), [1, 0, 0], [0, 1, 0]),     # heading east: nose points east
    ((0.0, 0.0, math.pi), [1, 0, 0], [-1, 0, 0]),    # heading south
    ((0.0, HALF_PI, 0.0), [1, 0, 0], [0, 0, -1]),    # nose straight up (z_f is down)
    ((HALF_PI, 0.0, 0.0), [0, 1, 0], [0, 0, 1]),     # right bank 90: right wing down
    ((HALF_PI, 0.0, 0.0), [0, 0, 1], [0, -1, 0]),    # ... and body z points west
    ((0.0, -HALF_PI, HALF_PI), [0, 0, 1], [0, -1, 0]),  # nose down heading east: belly west
])
def test_exact_90_deg_rotations(angles, body_axis, earth):
    R = F.body_to_earth(*angles)
    assert_allclose(R @ body_axis, earth, atol=1e-15)
    assert_allclose(F.earth_to_body(*angles) @ earth, body_axis, atol=1e-15)


def test_gravity_is_earth_weight_in_body_axes():
    phi, theta, psi = random_attitudes(20)
    W = 2500.0
    W_b = F.gravity_body(W, phi, theta)
    assert W_b.shape == (3, 20)
    expected = np.einsum("ijn,j->in", F.earth_to_body(phi, theta, psi), [0.0, 0.0, W])
    assert_allclose(W_b, expected, atol=1e-11)
    assert F.gravity_body(W, 0.0, 0.0) == pytest.approx([0.0, 0.0, W])


def test_euler_rates_and_body_rates_are_inverses():
    phi, theta, _ = random_attitudes(100)
    rng = np.random.default_rng(RNG_SEED + 4)
    pqr = rng.normal(size=(3, 100))
    rates = F.euler_rates(phi, theta, *pqr)
    assert_allclose(F.body_rates(phi, theta, *rates), pqr, atol=1e-12)
    assert_allclose(F.euler_rates(phi, theta, *F.body_rates(phi, theta, *pqr)), pqr,
                    atol=1e-12)
    # Level attitude: Euler rates are the body rates.
    assert F.euler_rates(0.0, 0.0, 0.1, 0.2, 0.3) == pytest.approx((0.1, 0.2, 0.3))


def test_euler_rates_against_dcm_derivative():
    # dR/dt = R [omega]x ties 7.3.17/7.3.18 to 7.3.12 independently.
    phi, theta, psi = 0.4, -0.7, 2.1
    pqr = np.array([0.3, -0.2, 0.5])
    rates = np.array(F.euler_rates(phi, theta, *pqr))
    h = 1e-6
    dR = (F.body_to_earth(*(np.array([phi, theta, psi]) + h * rates))
          - F.body_to_earth(*(np.array([phi, theta, psi]) - h * rates))) / (2 * h)
    p, q, r = pqr
    skew = np.array([[0, -r, q], [r, 0, -p], [-q, p, 0]])
    assert_allclose(dR, F.body_to_earth(phi, theta, psi) @ skew, atol=1e-9)


# --------------------------------------------------------------------------------------
# Quaternions
# --------------------------------------------------------------------------------------

def test_euler_quaternion_round_trip_and_dcm():
    phi, theta, psi = random_attitudes(200)
    e = F.euler_to_quaternion(phi, theta, psi)
    assert e.shape == (4, 200)
    assert_allclose(np.sum(e * e, axis=0), 1.0, atol=1e-15)
    assert_allclose(F.quaternion_to_euler(e), (phi, theta, psi), atol=1e-12)
    assert_allclose(F.quaternion_to_body_to_earth(e), F.body_to_earth(phi, theta, psi),
                    atol=1e-15)
    # Same rotation: -e and a scaled e give the same angles.
    assert_allclose(F.quaternion_to_euler(-3.0 * e), (phi, theta, psi), atol=1e-12)


def test_quaternion_to_euler_canonical_ranges():
    rng = np.random.default_rng(RNG_SEED + 5)
    e = rng.normal(size=(4, 500))
    phi, theta, psi = F.quaternion_to_euler(e)
    assert np.all((phi > -math.pi) & (phi <= math.pi))
    assert np.all((theta >= -HALF_PI) & (theta <= HALF_PI))
    assert np.all((psi >= 0.0) & (psi < 2 * math.pi))
    e_unit = F.quaternion_normalize(e)
    assert_allclose(F.body_to_earth(phi, theta, psi), F.quaternion_to_body_to_earth(e_unit),
                    atol=1e-14)


@pytest.mark.parametrize("e, expected", [
    ([0.0, 1.0, 0.0, 0.0], (math.pi, 0.0, 0.0)),    # bank 180 deg: phi = +pi, not -pi
    ([0.0, -1.0, 0.0, 0.0], (math.pi, 0.0, 0.0)),   # same rotation, other sign
    ([0.0, 0.0, 0.0, -1.0], (0.0, 0.0, math.pi)),   # heading south
    (F.euler_to_quaternion(0.0, 0.0, -1e-300), (0.0, 0.0, 0.0)),  # psi = 2 pi rounds to 0
])
def test_quaternion_to_euler_range_boundaries(e, expected):
    phi, theta, psi = F.quaternion_to_euler(e)
    assert (phi, theta, psi) == pytest.approx(expected, abs=1e-15)
    assert psi < 2 * math.pi


def test_equivalent_euler_triples():
    # Section 7.3: (0, 180, 0) deg and (180, 0, 180) deg are the same orientation.
    angles = F.quaternion_to_euler(F.euler_to_quaternion(0.0, math.pi, 0.0))
    assert angles == pytest.approx((math.pi, 0.0, math.pi), abs=1e-15)


@pytest.mark.parametrize("theta", [HALF_PI, -HALF_PI])
def test_quaternion_to_euler_at_gimbal_lock(theta):
    phi, psi = 0.3, 0.5
    e = F.euler_to_quaternion(phi, theta, psi)
    phi_l, theta_l, psi_l = F.quaternion_to_euler(e)
    assert theta_l == pytest.approx(theta, abs=1e-15)
    assert psi_l == 0.0
    # theta = +90 fixes phi - psi, theta = -90 fixes phi + psi.
    assert phi_l == pytest.approx(phi - psi if theta > 0 else phi + psi, abs=1e-15)
    assert_allclose(F.body_to_earth(phi_l, theta_l, psi_l), F.body_to_earth(phi, theta, psi),
                    atol=1e-15)


@pytest.mark.parametrize("theta", [NEAR, -NEAR, HALF_PI - 1e-9])
def test_quaternion_to_euler_near_gimbal_lock(theta):
    e = F.euler_to_quaternion(0.3, theta, 0.5)
    phi_l, theta_l, psi_l = F.quaternion_to_euler(e)
    assert theta_l == pytest.approx(theta, abs=1e-14)        # no asin: full accuracy
    assert_allclose(F.body_to_earth(phi_l, theta_l, psi_l), F.body_to_earth(0.3, theta, 0.5),
                    atol=1e-14)
    if abs(theta) == NEAR:
        assert (phi_l, psi_l) == pytest.approx((0.3, 0.5), abs=1e-8)


def test_quaternion_rates_match_differentiated_euler_quaternion():
    # d/dt e(phi, theta, psi) along the Euler rates of 7.3.18, by a CasADi Jacobian.
    angles = ca.SX.sym("angles", 3)
    jac = ca.Function("dedangles", [angles],
                      [ca.jacobian(F.euler_to_quaternion(*ca.vertsplit(angles)), angles)])
    rng = np.random.default_rng(RNG_SEED + 6)
    for phi, theta, psi in zip(*random_attitudes(20)):
        p, q, r = rng.normal(size=3)
        euler_dot = np.array(F.euler_rates(phi, theta, p, q, r))
        expected = np.array(jac([phi, theta, psi])) @ euler_dot
        e = F.euler_to_quaternion(phi, theta, psi)
        e_dot = F.quaternion_rates(e, p, q, r)
        assert_allclose(e_dot, expected, atol=1e-12)
        assert float(e @ e_dot) == pytest.approx(0.0, abs=1e-15)  # norm preserved


def test_quaternion_normalize():
    e = F.quaternion_normalize([2.0, 0.0, -2.0, 1.0])
    assert_allclose(e, [2 / 3, 0.0, -2 / 3, 1 / 3], atol=1e-16)
    e_sym = F.quaternion_normalize(ca.DM([0.0, 0.0, 0.0, 5.0]))
    assert isinstance(e_sym, ca.DM) and e_sym.shape == (4, 1)
    assert_allclose(np.array(e_sym).ravel(), [0, 0, 0, 1])


# --------------------------------------------------------------------------------------
# Every public function: float, numpy, DM, SX and MX give the same numbers
# --------------------------------------------------------------------------------------

E0 = tuple(F.euler_to_quaternion(0.4, -0.3, 1.1))
CASES = [  # (function, positional args; a 4-tuple is a quaternion argument, kwargs)
    (F.aero_angles, (120.0, -30.0, 45.0), {}),
    (F.aero_angles, (120.0, -30.0, 45.0), {"sideslip": "experimental"}),
    (F.body_velocity, (300.0, 0.3, -0.2), {}),
    (F.body_velocity, (300.0, 0.3, -0.2), {"sideslip": "experimental"}),
    (F.sideslip_analytic, (0.3, 0.7), {}),
    (F.sideslip_experimental, (0.3, 0.7), {}),
    (F.sideslip_derivative_analytic, (0.25, 0.7, 0.4), {}),
    (F.sideslip_derivative_experimental, (0.25, 0.7, 0.3), {}),
    (F.body_to_earth, (0.4, -0.3, 1.1), {}),
    (F.earth_to_body, (0.4, -0.3, 1.1), {}),
    (F.gravity_body, (2500.0, 0.4, -0.3), {}),
    (F.euler_rates, (0.4, -0.3, 0.1, -0.2, 0.3), {}),
    (F.body_rates, (0.4, -0.3, 0.1, -0.2, 0.3), {}),
    (F.euler_to_quaternion, (0.4, -0.3, 1.1), {}),
    (F.quaternion_to_euler, (E0,), {}),
    (F.quaternion_to_body_to_earth, (E0,), {}),
    (F.quaternion_rates, (E0, 0.1, -0.2, 0.3), {}),
    (F.quaternion_normalize, (tuple(2 * x for x in E0),), {}),
]
CASE_IDS = [f"{fn.__name__}-{kw.get('sideslip', '')}" for fn, _, kw in CASES]


def as_outputs(result):
    """A function's result as a list of numpy arrays, matrices and vectors kept whole."""
    parts = result if isinstance(result, tuple) else (result,)
    return [np.array(p, dtype=float) for p in parts]


def _reference(fn, args, kw):
    return as_outputs(fn(*args, **kw))


@pytest.mark.parametrize("fn, args, kw", CASES, ids=CASE_IDS)
def test_float_input_gives_numpy(fn, args, kw):
    result = fn(*args, **kw)
    for part in (result if isinstance(result, tuple) else (result,)):
        assert isinstance(part, (float, np.floating, np.ndarray))
        if isinstance(part, np.ndarray):
            assert part.shape in ((3,), (4,), (3, 3))


@pytest.mark.parametrize("fn, args, kw", CASES, ids=CASE_IDS)
def test_numpy_arrays_are_elementwise(fn, args, kw):
    n = 3
    offsets = np.array([0.0, 0.01, -0.02])
    vec_args = [np.array(a, dtype=float)[:, None] * (1 + offsets) if isinstance(a, tuple)
                else a * (1 + offsets) for a in args]
    batch = as_outputs(fn(*vec_args, **kw))
    for k in range(n):
        single = _reference(fn, [x[..., k] if np.ndim(x) == 2 else x[k] for x in vec_args], kw)
        for b, s in zip(batch, single):
            assert b.shape == s.shape + (n,)
            assert_allclose(b[..., k], s, rtol=1e-14, atol=1e-14)


@pytest.mark.parametrize("kind", [ca.SX, ca.MX])
@pytest.mark.parametrize("fn, args, kw", CASES, ids=CASE_IDS)
def test_symbolic_input_matches_numeric(fn, args, kw, kind):
    syms = [kind.sym(f"a{i}", 4 if isinstance(a, tuple) else 1) for i, a in enumerate(args)]
    result = fn(*syms, **kw)
    parts = list(result) if isinstance(result, tuple) else [result]
    for part in parts:
        assert isinstance(part, kind)
        assert part.shape in ((1, 1), (3, 1), (4, 1), (3, 3))
    f = ca.Function("f", syms, parts)
    values = f(*[ca.DM(list(a)) if isinstance(a, tuple) else a for a in args])
    values = values if isinstance(values, tuple) else (values,)
    for got, want in zip(values, _reference(fn, args, kw)):
        got = np.array(got, dtype=float)
        assert_allclose(got.reshape(want.shape), want, rtol=1e-14, atol=1e-13)


@pytest.mark.parametrize("fn, args, kw", CASES, ids=CASE_IDS)
def test_dm_input_gives_dm(fn, args, kw):
    dm_args = [ca.DM(list(a)) if isinstance(a, tuple) else ca.DM(a) for a in args]
    result = fn(*dm_args, **kw)
    parts = result if isinstance(result, tuple) else (result,)
    for got, want in zip(parts, _reference(fn, args, kw)):
        assert isinstance(got, ca.DM)
        assert_allclose(np.array(got).reshape(want.shape), want, rtol=1e-14, atol=1e-13)


def test_mixed_float_and_sx_gives_sx():
    theta = ca.SX.sym("theta")
    R = F.body_to_earth(0.4, theta, 1.1)
    assert isinstance(R, ca.SX) and R.shape == (3, 3)
    V, alpha, beta = F.aero_angles(120.0, ca.SX.sym("v"), 45.0)
    assert all(isinstance(x, ca.SX) for x in (V, alpha, beta))  # alpha has no v in it
    e = F.quaternion_rates([1.0, 0.0, 0.0, 0.0], 0.1, ca.SX.sym("q"), 0.0)
    assert isinstance(e, ca.SX) and e.shape == (4, 1)
    e_list = F.quaternion_to_euler([ca.SX.sym("e0"), 0.0, 0.0, 0.0])
    assert all(isinstance(x, ca.SX) for x in e_list)


def test_casadi_column_inputs_elementwise_for_scalar_formulas():
    u = ca.DM([100.0, 50.0])
    V, alpha, _ = F.aero_angles(u, 0.0, ca.DM([0.0, 50.0]))
    assert_allclose(np.array(alpha).ravel(), [0.0, math.pi / 4])


# --------------------------------------------------------------------------------------
# Bad input
# --------------------------------------------------------------------------------------

@pytest.mark.parametrize("call", [
    lambda: F.aero_angles(1.0, 0.0, 0.0, sideslip="foo"),
    lambda: F.body_velocity(1.0, 0.0, 0.0, sideslip="foo"),
])
def test_unknown_sideslip_keyword(call):
    with pytest.raises(ValueError,
                       match=r"sideslip must be 'analytic' or 'experimental', got 'foo'"):
        call()


@pytest.mark.parametrize("fn, extra", [
    (F.quaternion_to_euler, ()), (F.quaternion_to_body_to_earth, ()),
    (F.quaternion_rates, (0.1, 0.2, 0.3)), (F.quaternion_normalize, ()),
])
@pytest.mark.parametrize("bad", [[1.0, 0.0, 0.0], np.zeros(5), ca.SX.sym("e", 3),
                                 ca.DM.zeros(2, 2), [ca.SX.sym("a"), 0.0, 0.0]])
def test_wrong_quaternion_size(fn, extra, bad):
    with pytest.raises(ValueError, match=r"\be must be a quaternion with 4 elements"):
        fn(bad, *extra)


@pytest.mark.parametrize("V", [-1.0, np.array([10.0, -0.5]), ca.DM(-3.0)])
def test_negative_airspeed(V):
    with pytest.raises(ValueError, match=r"^V must be a non-negative airspeed"):
        F.body_velocity(V, 0.1, 0.1)


def test_out_of_domain_sideslip_is_an_error_not_clipped():
    with pytest.raises(ValueError, match=r"^beta is an experimental sideslip"):
        F.body_velocity(100.0, 0.2, deg(95.0), sideslip="experimental")
    with pytest.raises(ValueError, match=r"^beta_e is an experimental sideslip"):
        F.sideslip_analytic(np.array([0.1, 2.0]), 0.3)
    with pytest.raises(ValueError, match=r"^alpha and beta \(analytic"):
        F.body_velocity(100.0, deg(120.0), deg(10.0))
    with pytest.raises(ValueError, match=r"^alpha and beta_a \(analytic"):
        F.sideslip_experimental(deg(10.0), deg(120.0))
    with pytest.raises(ValueError, match=r"nonzero"):
        F.quaternion_normalize(np.zeros(4))


def test_matrix_functions_reject_casadi_vectors():
    with pytest.raises(ValueError, match=r"scalar \(1×1\) CasADi"):
        F.body_to_earth(ca.SX.sym("phi", 2), 0.0, 0.0)


def test_public_functions_document_every_parameter():
    for name in F.__all__:
        fn = getattr(F, name)
        doc = inspect.getdoc(fn)
        assert "Parameters" in doc and "Returns" in doc, name
        assert "[rad" in doc or "[-]" in doc, name  # units are stated
        for param in inspect.signature(fn).parameters:
            assert param in doc, (name, param)
