"""A 10 s elevator doublet from trim: aerotraj's simulation of the imported model against JSBSim's.

JSBSim's flight control system is stopped after its trim (the surfaces held, the
elevator driven directly: :func:`jsbsim_reference.doublet`), its propulsion model too
(the thrust held at its trim value, as the model's control ``T`` is); aerotraj starts
from its own trim of the imported model (the parameters of ``test_jsbsim_trim``) and
integrates the same doublet with CVODES.

JSBSim's trimmed flight is straight in the Earth-fixed frame (q = 0), so over a round
Earth it climbs away from the local horizontal (V²t²/2R: 1.5 ft in 10 s at 780 ft/s) and
slows: the response compared is JSBSim's doublet run minus the same run without the
doublet. JSBSim runs at dt = 1/4000 s with Adams-Bashforth 4 for every integrator and
the doublet's edges on whole steps (with the edges off the steps the speed's response,
which follows the doublet's net area, moved by 5 %; JSBSim's q just after an edge is
first order in dt: 1.3 % of the excursion off at 1 ms, 0.3 % at 1/4000 s). Both fly in
the standard atmosphere at their altitude (the model's ``density="atmosphere"``: the
phugoid's density change matters to the speed). The c172p's propeller wash on the tail
follows the airspeed at the held thrust in both (momentum theory; holding it fixed in
JSBSim put the speed 3 % off).

The tolerance (the issue's 2 %) is on the excursion: max |Δx_aerotraj − Δx_JSBSim| ≤
0.02 max |Δx_JSBSim| for x = α, q, V, Δx the change from the start.
"""

import math

import numpy as np
import pytest

import jsbsim_reference as ref
from test_jsbsim_trim import GEAR_UP, matched_parameters

import aerotraj
from aerotraj.models.aircraft import aircraft_model
from aerotraj.simulate import PiecewiseConstant, simulate
from aerotraj.trim import Level

AMPLITUDE = math.radians(1.0)
DT = 2.5e-4


def jsbsim_response(aircraft, V, h):
    """JSBSim's doublet run, its baseline run, and the response (difference) of α, q, V."""
    run = ref.doublet(aircraft, V, h, amplitude=AMPLITUDE, dt=DT, properties=GEAR_UP)
    still = ref.doublet(aircraft, V, h, amplitude=0.0, dt=DT, properties=GEAR_UP)
    assert np.array_equal(run["t"], still["t"])
    return run, {k: run[k] - still[k] for k in ("alpha", "q", "V")}


def aerotraj_response(aircraft, V, h, start, t):
    model = aircraft_model(f"jsbsim:{aircraft}", density="atmosphere")
    p = matched_parameters(model, start, ref.environment(aircraft, h))
    del p["rho"], p["a"]
    point = aerotraj.trim(model, Level(V, h), p=p)
    assert point.success, point.message
    u0 = {n: point[n] for n in model.control_names}
    values = {n: [u0[n]] * 4 for n in model.control_names}
    values["de"] = [u0["de"], u0["de"] + AMPLITUDE, u0["de"] - AMPLITUDE, u0["de"]]
    controls = PiecewiseConstant([0.0, 1.0, 1.5, 2.0, t[-1] + 1.0], values)
    traj = simulate(model, {n: point[n] for n in model.state_names}, p=p, u=controls, grid=t)
    return {k: np.asarray(traj[k]) - point[k] for k in ("alpha", "q", "V")}


@pytest.mark.parametrize("aircraft, V, h", [("c172p", 169.0, 4000.0), ("737", 780.0, 35000.0)])
def test_doublet_history_matches_jsbsim(aircraft, V, h):
    run, jsb = jsbsim_response(aircraft, V, h)
    every = slice(None, None, 5)                                     # compared every 5 steps (1.25 ms)
    ours = aerotraj_response(aircraft, V, h, run["trim"], run["t"][every])
    assert np.max(np.abs(jsb["alpha"])) > math.radians(0.1)          # a real excursion
    for key in ("alpha", "q", "V"):
        scale = np.max(np.abs(jsb[key]))
        assert np.max(np.abs(ours[key] - jsb[key][every])) <= 0.02 * scale, key
