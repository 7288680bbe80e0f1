"""Modal analysis (aerotraj.modes): eigenvalue formulas, neutral and defective modes,
naming by eigenvector content, on matrices whose answers are known in closed form."""

import math

import numpy as np
import pytest

from aerotraj.modes import Mode, modal_analysis


def oscillator(wn, zeta):
    """ẍ + 2ζωn ẋ + ωn² x = 0 as a first-order system: λ = −ζωn ± iωn sqrt(1 − ζ²)."""
    return np.array([[0.0, 1.0], [-wn**2, -2 * zeta * wn]])


@pytest.mark.parametrize("wn, zeta", [(2.0, 0.3), (0.2, 0.05), (5.0, -0.1)])
def test_oscillator_mode_quantities_follow_the_eigenvalue_formulas(wn, zeta):
    (mode,) = modal_analysis(oscillator(wn, zeta), ["x", "xdot"])
    sigma, omega = -zeta * wn, wn * math.sqrt(1 - zeta**2)
    assert mode.kind == "oscillatory" and mode.name == "oscillatory"
    assert mode.eigenvalue == pytest.approx(complex(sigma, omega), rel=1e-12)
    assert mode.eigenvalues[1] == pytest.approx(complex(sigma, -omega), rel=1e-12)
    assert mode.wn == pytest.approx(wn, rel=1e-12)
    assert mode.zeta == pytest.approx(zeta, rel=1e-12)
    assert mode.damped_frequency == pytest.approx(omega, rel=1e-12)
    assert mode.period == pytest.approx(2 * math.pi / omega, rel=1e-12)
    if zeta > 0:
        assert mode.stable and mode.time_to_double is None
        assert mode.time_to_half == pytest.approx(math.log(2) / (zeta * wn), rel=1e-12)
    else:
        assert not mode.stable and mode.time_to_half is None
        assert mode.time_to_double == pytest.approx(math.log(2) / (-zeta * wn), rel=1e-12)
    # the amplitude really halves (doubles) in that time: |exp(λ t)| = 1/2 (2)
    t = mode.time_to_half or mode.time_to_double
    assert abs(np.exp(mode.eigenvalue * t)) == pytest.approx(0.5 if zeta > 0 else 2.0, rel=1e-12)


def test_real_roots_have_unit_damping_and_no_period():
    A = np.diag([-3.0, 0.5])
    modes = {m.eigenvalue.real: m for m in modal_analysis(A, ["a", "b"])}
    stable, unstable = modes[-3.0], modes[0.5]
    assert stable.kind == unstable.kind == "aperiodic"
    assert stable.zeta == 1.0 and unstable.zeta == -1.0
    assert stable.period is None and stable.wn == 3.0
    assert stable.time_to_half == pytest.approx(math.log(2) / 3.0)
    assert unstable.time_to_double == pytest.approx(math.log(2) / 0.5)


def test_every_eigenvalue_belongs_to_one_mode_and_each_shape_is_an_eigenvector():
    rng = np.random.default_rng(3)
    A = rng.normal(size=(7, 7))
    modes = modal_analysis(A, [f"s{i}" for i in range(7)])
    got = sorted((lam for m in modes for lam in m.eigenvalues), key=lambda z: (z.real, z.imag))
    want = sorted(np.linalg.eigvals(A), key=lambda z: (z.real, z.imag))
    np.testing.assert_allclose(got, want, rtol=1e-10, atol=1e-12)
    for m in modes:
        v = m.eigenvector
        np.testing.assert_allclose(A @ v, m.eigenvalue * v, atol=1e-10 * np.abs(v).max())


def test_states_nothing_depends_on_are_split_off_as_neutral_modes():
    # x_f integrates u, y_f integrates psi (a Jordan chain), u decays: eigenvalues 0, 0, 0, -1
    names = ["u", "x_f", "y_f", "psi"]
    A = np.zeros((4, 4))
    A[0, 0] = -1.0          # u̇ = −u
    A[1, 0] = 1.0           # ẋ_f = u
    A[2, 3] = 100.0         # ẏ_f = V ψ
    modes = {m.name: m for m in modal_analysis(A, names, x0=[100.0, 0, 0, 0])}
    # the decay of speed alone is longitudinal with no α content: a real phugoid root
    assert set(modes) == {"position x_f", "position y_f", "heading", "phugoid (aperiodic)"}
    assert not modes["position x_f"].generalized and not modes["position y_f"].generalized
    heading = modes["heading"]
    assert heading.generalized and heading.eigenvalue == 0
    # a generalised eigenvector: A v is not zero but A² v is (rank-2 Jordan chain)
    v = heading.eigenvector
    assert np.abs(A @ v).max() > 0 and np.abs(A @ A @ v).max() == 0
    decay = [m for m in modes.values() if m.kind == "aperiodic"][0]
    np.testing.assert_allclose(A @ decay.eigenvector, -decay.eigenvector, atol=1e-14)


def test_neutral_mode_has_undefined_damping_and_serialises_without_nan():
    (m,) = [m for m in modal_analysis(np.zeros((1, 1)), ["x_f"])]
    assert m.kind == "neutral" and m.wn == 0 and math.isnan(m.zeta)
    d = m.to_dict()
    assert d["zeta"] is None and d["period"] is None and d["eigenvalue"] == [0.0, 0.0]


def test_eigenvector_is_normalised_on_the_dimensionless_scale():
    # a pure pitch oscillation θ̈ = −4θ: q = λθ, so q/|λ| and θ are equally large
    A = np.array([[0.0, -4.0], [1.0, 0.0]])       # states q, theta
    (m,) = modal_analysis(A, ["q", "theta"])
    content = m.content
    assert max(content.values()) == pytest.approx(1.0)
    assert content["q"] == pytest.approx(content["theta"], rel=1e-12)


def test_bad_matrix_shape_names_the_states():
    with pytest.raises(ValueError, match="expected \\(3, 3\\) for states a, b, c"):
        modal_analysis(np.eye(2), ["a", "b", "c"])


def test_mode_repr_and_shape():
    (m,) = modal_analysis(oscillator(1.0, 0.5), ["x", "xdot"])
    assert isinstance(m, Mode) and "±" in repr(m)
    assert set(m.shape) == {"x", "xdot"}
