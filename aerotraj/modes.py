"""Modal analysis of a linear flight model: eigenvalues, eigenvectors and named modes.

The eigenvalues λ = σ ± iω of the state matrix A of a small-disturbance model
(Phillips 7.5) are the roots of its characteristic equation; each real root or
complex pair is a *mode*. The modes of an airplane in steady flight are named by what
their eigenvectors contain (the mode shapes):

==================  ===========================  ==================================
mode                eigenvalue                   eigenvector content
==================  ===========================  ==================================
short period        fast oscillatory             α (Δw/V) and q; little Δu
phugoid             slow oscillatory             Δu and θ; little α
roll                fast real                    p and φ; little ψ
spiral              slow real                    φ and ψ (heading)
Dutch roll          oscillatory                  β (Δv/V), r and φ
height              slow real or zero (1)        z_f with Δu
position x_f, ...   zero                         one position state
heading             zero                         ψ
quaternion norm     −2k (or 0)                   the operating quaternion itself
==================  ===========================  ==================================

The content is compared on a dimensionless scale: velocities divided by the airspeed
V (Δw/V ≈ Δα, Δv/V ≈ Δβ), angular rates divided by |λ| (the angle they sweep in one
time constant), positions multiplied by |λ|/V, angles as they are and quaternion
components doubled (a small rotation δ changes the quaternion by δ/2). The
eigenvector of each mode is normalised so that its largest dimensionless component is
1 (real and positive).

Neutral modes. States that no rate depends on (the positions x_f, y_f, z_f with
constant density, then the heading ψ, which only the position rates depend on) are
split off exactly before the eigenvalue problem is solved: each adds a zero eigenvalue
whose mode shape is that state alone. For ψ this is a *generalised* eigenvector: a
heading change makes the track drift sideways (Δẏ_f = V Δψ), so the zero eigenvalue
of heading and cross-track position is defective (a Jordan chain);
:attr:`Mode.generalized` says so.

(1) With density from the atmosphere z_f is not split off: it couples into the
longitudinal dynamics, and the root this coupling adds (the one left over when the
eigenvalues without the z_f row and column are matched to those with it) is the
*height* mode, slow and real. With thrust independent of speed and density and
coefficients independent of speed (``navion.json``), level flight at the same dynamic
pressure is a trim at every height, so the height mode is then exactly neutral; its
shape still carries the speed change (Δu/V = −Δρ/(2ρ)), which tells it from the pure
position shift ``"position z_f"`` of constant density.

Quaternion models carry four attitude states for three rotations; the redundant
direction (the operating quaternion itself, a change of its norm) is reported as the
constraint mode ``"quaternion norm (constraint)"``, with eigenvalue −2k for the
normalisation gain k of :func:`~aerotraj.models.quaternion_model` (0 without it). Its
other modes are those of the Euler-angle model; their content in φ, θ, ψ is read
through the Jacobian of the model's Euler-angle outputs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Mapping, Sequence

import numpy as np

__all__ = ["Mode", "modal_analysis", "LONGITUDINAL_SIGNALS", "LATERAL_SIGNALS", "QUATERNION_STATES"]

#: Signals of the longitudinal motion (7.5) used to name modes.
LONGITUDINAL_SIGNALS = ("u", "w", "q", "theta")
#: Signals of the lateral motion (7.5) used to name modes.
LATERAL_SIGNALS = ("v", "p", "r", "phi", "psi")
#: Attitude states of a quaternion model (scalar first).
QUATERNION_STATES = ("e0", "ex", "ey", "ez")
_VELOCITIES = ("u", "v", "w")
_RATES = ("p", "q", "r")
_ANGLES = ("phi", "theta", "psi")
_POSITIONS = ("x_f", "y_f", "z_f")
_SIGNALS = _VELOCITIES + _RATES + _ANGLES + _POSITIONS

#: A non-zero eigenvalue smaller than this (relative to the largest |A| entry) is neutral.
NEUTRAL_TOLERANCE = 1e-9


@dataclass(frozen=True, eq=False)
class Mode:
    """One mode of a linear model: a real eigenvalue or a complex-conjugate pair.

    Parameters
    ----------
    name : str
        ``"short period"``, ``"phugoid"``, ``"roll"``, ``"spiral"``, ``"Dutch roll"``,
        ``"height"``, ``"position x_f"`` (``y_f``, ``z_f``), ``"heading"``,
        ``"quaternion norm (constraint)"``; a model without the book's state names gets
        ``"oscillatory"`` / ``"aperiodic"`` / ``"neutral <state>"``.
    eigenvalue : complex
        λ = σ + iω [1/s, or 1/unit of the independent variable]; for a pair the member
        with ω > 0 (the other is its conjugate).
    eigenvector : numpy.ndarray
        Complex mode shape in the order of :attr:`state_names`, normalised so that its
        largest dimensionless component (module notes) is 1.
    state_names : tuple of str
        Names of the eigenvector's components.
    kind : {"oscillatory", "aperiodic", "neutral", "constraint"}
        Complex pair, real non-zero root, zero root, or the quaternion's redundant
        direction.
    generalized : bool
        True if :attr:`eigenvector` is a generalised eigenvector of a defective zero
        eigenvalue (heading; see the module notes): ``A v`` is then a neutral mode
        shape, not zero.
    content : dict
        Dimensionless magnitude of each of the book's signals (u v w p q r phi theta
        psi x_f y_f z_f, those the model has) in the normalised mode shape; the largest
        is 1 except for neutral modes. Used to name the mode.
    independent_unit : str
        Unit of the independent variable (``"s"``): time quantities are in it.
    """

    name: str
    eigenvalue: complex
    eigenvector: np.ndarray
    state_names: tuple[str, ...]
    kind: str
    generalized: bool = False
    content: Mapping[str, float] = None
    independent_unit: str = "s"

    @property
    def oscillatory(self) -> bool:
        """True for a complex-conjugate pair."""
        return self.kind == "oscillatory"

    @property
    def eigenvalues(self) -> tuple[complex, ...]:
        """Both members of a pair (ω > 0 first), or the one real eigenvalue."""
        lam = complex(self.eigenvalue)
        return (lam, lam.conjugate()) if self.oscillatory else (lam,)

    @property
    def wn(self) -> float:
        """Natural frequency |λ| = sqrt(σ² + ω²) [rad/s]; for a real root, |σ|."""
        return abs(complex(self.eigenvalue))

    @property
    def zeta(self) -> float:
        """Damping ratio −σ/|λ| (1 for a stable real root, −1 unstable, nan if λ = 0)."""
        lam = complex(self.eigenvalue)
        return -lam.real / abs(lam) if lam != 0 else math.nan

    @property
    def damped_frequency(self) -> float:
        """ω = |Im λ| [rad/s] (0 for a real root)."""
        return abs(complex(self.eigenvalue).imag)

    @property
    def period(self) -> float | None:
        """Damped period 2π/ω [s]; ``None`` for a non-oscillatory mode."""
        return 2 * math.pi / self.damped_frequency if self.oscillatory else None

    @property
    def time_to_half(self) -> float | None:
        """Time to half amplitude ln 2/(−σ) [s] for a decaying mode, else ``None``."""
        sigma = complex(self.eigenvalue).real
        return math.log(2) / -sigma if sigma < 0 else None

    @property
    def time_to_double(self) -> float | None:
        """Time to double amplitude ln 2/σ [s] for a growing mode, else ``None``."""
        sigma = complex(self.eigenvalue).real
        return math.log(2) / sigma if sigma > 0 else None

    @property
    def stable(self) -> bool:
        """True if the mode decays (σ < 0)."""
        return complex(self.eigenvalue).real < 0

    @property
    def shape(self) -> dict[str, complex]:
        """The eigenvector by state name (physical units of each state)."""
        return dict(zip(self.state_names, (complex(c) for c in self.eigenvector)))

    def to_dict(self) -> dict:
        """JSON-ready summary: name, kind, eigenvalue ``[re, im]``, wn, zeta, period, ...

        Quantities that do not apply (the period of a real root, the damping of a zero
        root) are ``None``.
        """
        lam = complex(self.eigenvalue)

        def number(value):
            return None if value is None or not math.isfinite(value) else float(value)

        return {"name": self.name, "kind": self.kind, "eigenvalue": [lam.real, lam.imag],
                "wn": number(self.wn), "zeta": number(self.zeta), "period": number(self.period),
                "time_to_half": number(self.time_to_half), "time_to_double": number(self.time_to_double),
                "generalized": self.generalized,
                "shape": {n: [c.real, c.imag] for n, c in self.shape.items()}}

    def __repr__(self) -> str:
        lam = complex(self.eigenvalue)
        pm = f" ± {abs(lam.imag):.5g}i" if self.oscillatory else ""
        return f"Mode({self.name!r}, λ = {lam.real:.5g}{pm}, wn = {self.wn:.4g}, zeta = {self.zeta:.4g})"


def modal_analysis(A, state_names: Sequence[str], *, x0=None, signals: Mapping[str, np.ndarray] | None = None,
                   independent_unit: str = "s") -> list[Mode]:
    """Eigenvalues and eigenvectors of ``A``, grouped into named modes.

    Parameters
    ----------
    A : array_like, shape (n, n)
        State matrix of ``Δẋ = A Δx + B Δu`` [1/s].
    state_names : sequence of str
        Names of the states (the book's ``u v w p q r x_f y_f z_f phi theta psi`` or
        ``e0 ex ey ez`` are recognised for naming).
    x0 : array_like, optional
        Operating point; gives the airspeed V for the dimensionless scaling (from u, v,
        w) and the operating quaternion of a quaternion model. Default: V = 1.
    signals : mapping of str to array_like, optional
        Rows ``∂signal/∂x`` for book signals that are not states (φ, θ, ψ of a
        quaternion model, from its Euler-angle outputs).
    independent_unit : str
        Unit of the independent variable, recorded in the modes.

    Returns
    -------
    list of Mode
        Sorted: oscillatory and aperiodic modes by decreasing |λ|, then the constraint
        and the neutral modes. Every eigenvalue of ``A`` belongs to exactly one mode.
    """
    A = np.asarray(A, dtype=float)
    names = tuple(state_names)
    n = len(names)
    if A.shape != (n, n):
        raise ValueError(f"A has shape {A.shape}, expected ({n}, {n}) for states {', '.join(names)}")
    x0 = np.zeros(n) if x0 is None else np.asarray(x0, dtype=float).reshape(-1)
    rows = _signal_rows(names, signals or {})
    speed = math.sqrt(sum(x0[names.index(c)] ** 2 for c in _VELOCITIES if c in names)) or 1.0
    scale_tol = NEUTRAL_TOLERANCE * max(1.0, float(np.abs(A).max(initial=0.0)))

    neutral, rest = _split_neutral(A)
    modes = [_neutral_mode(A, names, k, rows, speed, independent_unit) for k in neutral]
    if not rest:
        return _ordered(_unique_names(modes))
    A_rr = A[np.ix_(rest, rest)]
    lam, vec = np.linalg.eig(A_rr)
    zero = [j for j in range(len(lam)) if abs(lam[j]) <= scale_tol]
    if len(zero) > 1:
        signal_matrix = np.array([row[rest] * _signal_scale(k, 0j, speed) for k, row in rows.items()])
        vec[:, zero] = _null_basis(A_rr, vec[:, zero], _radial(names, x0, rest), signal_matrix, scale_tol)
    height = _height_root(A_rr, [names[k] for k in rest], lam, scale_tol)
    for j in range(len(lam)):
        if lam[j].imag < -scale_tol:          # the conjugate of a pair already taken
            continue
        real = abs(lam[j].imag) <= scale_tol
        ev = complex(lam[j].real, 0.0) if real else complex(lam[j])
        ev = 0j if abs(ev) <= scale_tol else ev
        full = _extend(A, rest, neutral, ev, vec[:, j])
        if real:
            full = full.real if np.abs(full.imag).max() <= 1e-12 * np.abs(full).max() else full
        mode = _make_mode(A, ev, full, names, x0, rows, speed, scale_tol, independent_unit)
        if j == height and mode.kind == "aperiodic":
            mode = replace(mode, name="height")
        modes.append(mode)
    return _ordered(_unique_names(modes))


def _height_root(A: np.ndarray, names: list[str], lam: np.ndarray, tol: float) -> int | None:
    """Index of the eigenvalue that the coupling of z_f (density varying with height) adds.

    The eigenvalues of ``A`` without the z_f row and column are matched to the nearest
    ones of ``A``; the one left over is the height mode. ``None`` if z_f is not coupled
    or the root left over is zero (a neutral height mode is named by its shape).
    """
    if "z_f" not in names:
        return None
    keep = [i for i, n in enumerate(names) if n != "z_f"]
    left = list(range(len(lam)))
    for mu in np.linalg.eigvals(A[np.ix_(keep, keep)]):
        left.remove(min(left, key=lambda j: abs(lam[j] - mu)))
    (j,) = left
    return j if abs(lam[j]) > tol else None


def _null_basis(A: np.ndarray, vectors: np.ndarray, radial: np.ndarray | None, signals: np.ndarray,
                tol: float) -> np.ndarray:
    """A basis of the null space of ``A`` for its repeated zero eigenvalues, one mode per vector.

    ``eig`` returns an arbitrary (and, if the eigenvalue is defective, nearly parallel)
    basis of a repeated eigenvalue's eigenspace. When the null space has the full
    dimension the singular vectors span it; the quaternion's radial direction, if in it,
    becomes the first vector (the constraint mode), and the others are combined so that
    each is 1 in a signal of its own and 0 in the other vectors' signals (Gauss–Jordan
    elimination on their content in ``signals``, rows ∂signal/∂x): heading and a neutral
    height mode come out separately. A defective zero eigenvalue keeps ``vectors``.
    """
    m = vectors.shape[1]
    _, sv, vt = np.linalg.svd(A)
    if sv[-m:].max() > tol:
        return vectors
    basis, first = vt[-m:].T, []
    if radial is not None and np.linalg.norm(basis.T @ radial) > 1 - 1e-9:
        u, _, _ = np.linalg.svd(basis - np.outer(radial, radial @ basis), full_matrices=False)
        basis, first = u[:, :m - 1], [radial]
    if len(signals):
        P, T, used = signals @ basis, np.eye(basis.shape[1]), []
        for i in range(basis.shape[1]):
            sub = np.abs(P[:, i:])
            sub[used] = 0.0
            r, c = np.unravel_index(int(np.argmax(sub)), sub.shape)
            if sub[r, c] <= 1e-12:
                break
            c += i
            P[:, [i, c]], T[:, [i, c]] = P[:, [c, i]], T[:, [c, i]]
            T[:, i], P[:, i] = T[:, i] / P[r, i], P[:, i] / P[r, i]
            for k in range(basis.shape[1]):
                if k != i:
                    T[:, k], P[:, k] = T[:, k] - P[r, k] * T[:, i], P[:, k] - P[r, k] * P[:, i]
            used.append(r)
        basis = basis @ T
    return np.column_stack(first + [basis]).astype(complex)


def _radial(names, x0, rest) -> np.ndarray | None:
    """The unit operating quaternion as a vector over the states ``rest`` (None without one)."""
    if not all(e in names for e in QUATERNION_STATES):
        return None
    r = np.zeros(len(names))
    idx = [names.index(e) for e in QUATERNION_STATES]
    r[idx] = x0[idx] / (np.linalg.norm(x0[idx]) or 1.0)
    return r[rest] if np.linalg.norm(r[rest]) > 0.999 else None


def _split_neutral(A: np.ndarray) -> tuple[list[int], list[int]]:
    """Indices of the states no remaining rate depends on (peeled iteratively), and the rest.

    A state whose column of A is zero within the remaining states adds an exact zero
    eigenvalue: ordering the peeled states last makes A block lower triangular with a
    nilpotent lower-right block.
    """
    rest, peeled = list(range(A.shape[0])), []
    while rest:
        zero = [k for k in rest if not np.any(A[rest, k])]
        if not zero:
            break
        peeled += zero
        rest = [k for k in rest if k not in zero]
    return peeled, rest


def _extend(A, rest, neutral, lam: complex, v_rest: np.ndarray) -> np.ndarray:
    """The full eigenvector from its part on the non-neutral states: (λI − A_NN) v_N = A_NR v_R."""
    full = np.zeros(A.shape[0], dtype=complex)
    full[rest] = v_rest
    if neutral:
        if lam == 0:
            return full          # a neutral mode of the reduced matrix (quaternion heading)
        A_nn = A[np.ix_(neutral, neutral)]
        rhs = A[np.ix_(neutral, rest)] @ v_rest
        full[neutral] = np.linalg.solve(lam * np.eye(len(neutral)) - A_nn, rhs)
    return full


def _signal_rows(names, signals) -> dict[str, np.ndarray]:
    """``∂signal/∂x`` rows of the book signals: unit rows for states, given rows otherwise."""
    rows = {}
    for s in _SIGNALS:
        if s in names:
            rows[s] = np.eye(len(names))[names.index(s)]
        elif s in signals:
            rows[s] = np.asarray(signals[s], dtype=float).reshape(-1)
    return rows


def _scales(names, lam: complex, speed: float, x0) -> np.ndarray:
    """Dimensionless weight of each state's component (module notes); other states relative to x0."""
    return np.array([_signal_scale(n, lam, speed) if n in _SIGNALS else 2.0 if n in QUATERNION_STATES
                     else 1 / max(1.0, abs(x0[i])) for i, n in enumerate(names)])


def _signal_scale(signal: str, lam: complex, speed: float) -> float:
    """Weight of a book signal: velocities 1/V, rates 1/|λ|, positions |λ|/V, angles 1."""
    rate = abs(lam) or 1.0
    if signal in _VELOCITIES:
        return 1 / speed
    if signal in _RATES:
        return 1 / rate
    if signal in _POSITIONS:
        return rate / speed
    return 1.0


def _content(v: np.ndarray, rows, lam: complex, speed: float) -> dict[str, float]:
    return {s: abs(complex(row @ v)) * _signal_scale(s, lam, speed) for s, row in rows.items()}


def _normalise(v: np.ndarray, weights: np.ndarray) -> np.ndarray:
    scaled = np.abs(v) * weights
    k = int(np.argmax(scaled))
    return v * (1.0 / (v[k] * weights[k])) if scaled[k] > 0 else v


def _neutral_mode(A, names, k: int, rows, speed, unit) -> Mode:
    v = np.zeros(len(names))
    v[k] = 1.0
    n = names[k]
    name = "heading" if n == "psi" else f"position {n}" if n in _POSITIONS else f"neutral {n}"
    return Mode(name, 0j, v, names, "neutral", generalized=bool(np.any(A[:, k])),
                content=_content(v, rows, 0j, speed), independent_unit=unit)


def _make_mode(A, lam: complex, v, names, x0, rows, speed, tol, unit) -> Mode:
    weights = _scales(names, lam, speed, x0)
    v = _normalise(v, weights)
    content = _content(v, rows, lam, speed)
    if _is_quaternion_norm(v, names, x0, weights):
        return Mode("quaternion norm (constraint)", lam, v, names, "constraint", content=content,
                    independent_unit=unit)
    if abs(lam) <= tol:
        generalized = bool(np.abs(A @ v).max() > tol * np.abs(v).max())    # A v = 0 for an eigenvector
        return Mode(_neutral_name(content, names, v, weights), 0j, v, names, "neutral", generalized,
                    content=content, independent_unit=unit)
    kind = "aperiodic" if lam.imag == 0 else "oscillatory"
    return Mode(_dynamic_name(kind, content), lam, v, names, kind, content=content, independent_unit=unit)


def _is_quaternion_norm(v, names, x0, weights) -> bool:
    """True if the mode shape is (almost) the operating quaternion itself: a change of its norm."""
    if not all(e in names for e in QUATERNION_STATES):
        return False
    idx = [names.index(e) for e in QUATERNION_STATES]
    e_hat = x0[idx] / (np.linalg.norm(x0[idx]) or 1.0)
    radial = abs(complex(e_hat @ v[idx])) * 2.0
    return radial >= 0.99 * np.linalg.norm(np.abs(v) * weights)


def _neutral_name(content, names, v, weights) -> str:
    """Name a neutral mode of the coupled states by its dominant signal (or state)."""
    if content and max(content.values()) > 0:
        dominant = max(content, key=content.get)
    else:
        dominant = names[int(np.argmax(np.abs(v) * weights))]
    if dominant == "psi":
        return "heading"
    if dominant == "z_f":
        return "height"        # z_f coupled to the rest (density from the atmosphere): not a pure shift
    return f"position {dominant}" if dominant in _POSITIONS else f"neutral {dominant}"


def _dynamic_name(kind: str, c: Mapping[str, float]) -> str:
    """Name a non-neutral mode by its dimensionless content (module notes)."""
    lon = sum(c.get(s, 0.0) ** 2 for s in LONGITUDINAL_SIGNALS)
    lat = sum(c.get(s, 0.0) ** 2 for s in LATERAL_SIGNALS)
    if lon == 0 and lat == 0:
        return kind
    if lon >= lat:
        pitching = c.get("w", 0.0) > c.get("u", 0.0)          # α rather than speed
        name = "short period" if pitching else "phugoid"
        return name if kind == "oscillatory" else f"{name} (aperiodic)"
    if kind == "oscillatory":
        return "Dutch roll" if c.get("v", 0.0) >= 0.1 * max(c.values()) else "roll-spiral (coupled)"
    return "roll" if c.get("phi", 0.0) >= c.get("psi", 0.0) else "spiral"


def _unique_names(modes: list[Mode]) -> list[Mode]:
    """Number repeated names: ``"roll"``, ``"roll (2)"``."""
    seen: dict[str, int] = {}
    out = []
    for m in sorted(modes, key=lambda m: -abs(m.eigenvalue)):
        seen[m.name] = seen.get(m.name, 0) + 1
        if seen[m.name] > 1:
            m = Mode(f"{m.name} ({seen[m.name]})", m.eigenvalue, m.eigenvector, m.state_names, m.kind,
                     m.generalized, m.content, m.independent_unit)
        out.append(m)
    return out


def _ordered(modes: list[Mode]) -> list[Mode]:
    order = {"oscillatory": 0, "aperiodic": 0, "constraint": 1, "neutral": 2}
    return sorted(modes, key=lambda m: (order[m.kind], -abs(m.eigenvalue), m.name))
