"""Path bounds on expressions of states and controls hold at every collocation point, for
every scheme, collocation degree and control degree.

The problem: x' = u, x(0) = 0, maximise x(1) subject to u − 0.1 x ≤ 1 and |u| ≤ 10. The
mixed bound is active all along: x' = 1 + 0.1 x, so x(t) = 10 (e^{0.1 t} − 1) and the
optimum is x(1) = 10 (e^{0.1} − 1) = 1.051709… (closed form). A transcription that
skips the bound where an interval's own control meets its last collocation point (Radau's
τ_d = 1) lets u reach 10 there and beats the truth.
"""

import math

import numpy as np
import pytest

from aerotraj.model import Var, make_model
from aerotraj.ocp import OptimalControlProblem

TRUE_OPTIMUM = 10.0 * (math.exp(0.1) - 1.0)


def integrator():
    return make_model("integrator", states=[Var("x", "m")], controls=[Var("u", "m/s")], parameters=[],
                      independent=Var("t", "s"), build=lambda s: ({"x": s["u"]}, [], []))


def collocation_values(sol):
    """u − 0.1 x at every collocation point with the interval's own control polynomial.

    Computed here from the raw NLP vector and the scheme's nodes (not through the
    solver's own column controls), interval by interval.
    """
    prob = sol.solver.problem
    d, N, ctrl = prob.scheme.degree, prob.intervals, prob.control
    w = np.asarray(sol.nlp["x"]).reshape(-1)
    ncol = N * (d + 1) + 1
    Z, U = w[:ncol], w[ncol:]
    cols = ctrl.columns(N)
    tau = prob.scheme.tau
    out = []
    for i in range(N):
        u_pts = ctrl.basis_matrix(tau[1:]) @ U[cols[:, i]]
        out.append(u_pts - 0.1 * Z[i * (d + 1) + 1:(i + 1) * (d + 1)])
    return np.concatenate(out)


CASES = [(points, degree, k, continuous) for points in ("legendre", "radau") for degree in (1, 2, 3)
         for k in range(degree + 1) for continuous in (False, True) if k >= 1 or not continuous]


@pytest.mark.parametrize("points, degree, k, continuous", CASES)
def test_mixed_bound_holds_at_every_collocation_point(points, degree, k, continuous):
    ocp = OptimalControlProblem(integrator(), intervals=10, degree=degree, points=points, control_degree=k,
                                continuous_controls=continuous)
    ocp.span(0.0, 1.0)
    ocp.initial_state({"x": 0.0})
    ocp.bound("u", lower=-10.0, upper=10.0)
    ocp.bound(ocp["u"] - 0.1 * ocp["x"], upper=1.0)
    ocp.maximize(terminal="x")
    sol = ocp.build(tol=1e-10).solve()
    assert sol.success, sol.message
    assert np.max(collocation_values(sol)) <= 1.0 + 1e-7
    assert sol.final["x"] == pytest.approx(TRUE_OPTIMUM, abs=0.01)      # 10 intervals: O(h) with constants
