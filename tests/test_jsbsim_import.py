"""The JSBSim importer: every shipped aircraft walked, and forces checked against JSBSim.

JSBSim itself (``tests/jsbsim_reference.py``, FCS stopped, surfaces held) is the
reference: at random states the imported force model must give JSBSim's aerodynamic
forces and moments about the CG to 1e-6 relative, and the mass balance JSBSim's weight,
CG and inertia tensor.
"""

import math
from pathlib import Path

import casadi as ca
import jsbsim
import jsbsim_reference as ref
import numpy as np
import pytest

from aerotraj.aero.jsbsim import (
    JSBSimError,
    JSBSimForces,
    jsbsim_root,
    load_jsbsim,
    shipped_aircraft,
)
from aerotraj.models.aircraft import aircraft_model

#: The shipped aircraft the importer cannot translate, and what its message names.
UNSUPPORTED = {
    "Camel": "moments/l-prop-lbsft",
    "J3Cub": "thrust-coefficient",
    "Submarine_Scout": "<limitation>",
    "ZLT-NT": "<limitation>",
    "ah1s": "aero/theta-downwash-delayed-rad",
    "blank": "not a JSBSim aircraft",
    "pc7": "thrust-coefficient",
    "pogo-jsbsim": "moments/l-prop-lbsft",
    "weather-balloon": "buoyant_forces/gas-cell/volume-ft3",
}


def _inputs(force: JSBSimForces, air: dict, phi: float, theta: float, W: float, h_sl: float, h_rho=None):
    """The force model's flight inputs at JSBSim's air data (α̇, β̇ through u̇ = 0, v̇, ẇ)."""
    u = air["V"] * math.cos(air["alpha"]) * math.cos(air["beta"])
    v = air["V"] * math.sin(air["beta"])
    w = air["V"] * math.sin(air["alpha"]) * math.cos(air["beta"])
    uw2 = u * u + w * w
    wdot = air["alphadot"] * uw2 / u
    vdot = (air["betadot"] * air["V"] ** 2 * math.sqrt(uw2) + v * w * wdot) / uw2
    r_rp = force.aircraft.mass.to_body(force.aircraft.metrics.aero_rp)
    down = np.array([-math.sin(theta), math.sin(phi) * math.cos(theta), math.cos(phi) * math.cos(theta)])
    R = frames_R_be(phi, theta, 0.0)
    v_e = R @ np.array([u, v, w])                       # no wind: the air velocity is over the ground
    return [u, v, w, air["p_aero"], air["q_aero"], air["r_aero"], 0.0, vdot, wdot, h_sl, air["h_agl"],
            h_sl if h_rho is None else h_rho,
            float(down @ r_rp), *v_e, air["rho"], air["a"], W, phi, theta]


def frames_R_be(phi, theta, psi):
    """Body → local (north, east, down) rotation (Phillips 7.3.12)."""
    cf, sf, ct, st, cp, sp = np.cos(phi), np.sin(phi), np.cos(theta), np.sin(theta), np.cos(psi), np.sin(psi)
    return np.array([[ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp],
                     [ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp],
                     [-st, sf * ct, cf * ct]])


def _random_parameter(prop: str, rng) -> float:
    if prop == "aero/stall-hyst-norm":
        return float(rng.integers(0, 2))
    if prop.endswith("-deg"):
        return float(rng.uniform(0.0, 30.0))
    if prop.endswith("-norm"):
        return float(rng.uniform(0.0, 1.0))
    return 0.0


def compare_with_jsbsim(name: str, V: tuple, seed: int, states: int = 3) -> float:
    """Worst relative difference of force and moment over random states (per vector norm)."""
    force = JSBSimForces(load_jsbsim(f"jsbsim:{name}"))
    rng = np.random.default_rng(seed)
    worst = 0.0
    for _ in range(states):
        speed, alpha, beta = rng.uniform(*V), rng.uniform(-0.1, 0.3), rng.uniform(-0.15, 0.15)
        phi, theta = rng.uniform(-0.5, 0.5), rng.uniform(-0.2, 0.2)
        de, da, dr = rng.uniform(-0.3, 0.3, 3)
        props = {prop: _random_parameter(prop, rng) for prop in force.parameter_properties.values()}
        surfaces = {"fcs/elevator-pos-rad": de, "fcs/left-aileron-pos-rad": da,
                    "fcs/right-aileron-pos-rad": -da, "fcs/rudder-pos-rad": dr}
        got = ref.aerodynamics(name, u=speed * math.cos(alpha) * math.cos(beta), v=speed * math.sin(beta),
                               w=speed * math.sin(alpha) * math.cos(beta), p=rng.uniform(-0.3, 0.3),
                               q=rng.uniform(-0.3, 0.3), r=rng.uniform(-0.3, 0.3), h=rng.uniform(2000, 20000),
                               phi=phi, theta=theta, surfaces=surfaces, properties=props,
                               read=tuple(props) + ("position/h-sl-ft",))
        controls = [de, da, dr] + ([0.0] if "T" in [c.name for c in force.controls] else [])
        # the values JSBSim used: the stall hysteresis is JSBSim's own discrete state at this α
        params = [got["read"][p] for p in force.parameter_properties.values()]
        W, h_sl = force.aircraft.mass.W, got["read"]["position/h-sl-ft"]
        out = force.aerodynamics()(_inputs(force, got["air"], phi, theta, W, h_sl), controls, params)
        for mine, theirs in ((out[2], got["force"]), (out[3], got["moment"])):
            mine = np.array(mine).ravel()
            assert np.all(np.isfinite(mine)), name
            scale = np.linalg.norm(theirs) or 1.0            # a sphere has no moment: absolute
            worst = max(worst, float(np.max(np.abs(mine - theirs))) / scale)
    return worst


@pytest.mark.parametrize("name, speeds", [
    ("c172p", (80.0, 220.0)),          # the light single
    ("737", (250.0, 750.0)),           # the airliner
    ("c310", (150.0, 350.0)),          # a twin
    ("f16", (300.0, 1200.0)),          # a jet fighter (Mach tables)
    ("SGS", (60.0, 150.0)),            # a glider
    ("X15", (500.0, 3000.0)),          # a rocket plane, supersonic
    ("wrightFlyer1903", (30.0, 60.0)),  # 3-D tables whose blocks have different grids
    ("Boeing314", (100.0, 300.0)),     # reads the calibrated airspeed
])
def test_aerodynamic_forces_and_moments_are_jsbsims(name, speeds):
    assert compare_with_jsbsim(name, speeds, seed=16, states=4) <= 1e-6


#: Imported aircraft JSBSim itself cannot run with its FCS stopped (its systems read
#: properties that then do not exist, or α̇ does not settle): not compared.
JSBSIM_CANNOT_HOLD = {"L17", "Pterosaur", "dr1", "f104", "fokker100", "fokker50", "paraglider"}


def test_every_other_imported_aircraft_has_jsbsims_forces():
    names = [n for n in shipped_aircraft() if n not in UNSUPPORTED and n not in JSBSIM_CANNOT_HOLD]
    assert len(names) >= 40
    for name in names:
        light = load_jsbsim(f"jsbsim:{name}").mass.W < 8000.0
        assert compare_with_jsbsim(name, (80.0, 250.0) if light else (250.0, 800.0), seed=7, states=1) <= 1e-6, name


@pytest.mark.filterwarnings("ignore::PendingDeprecationWarning")     # jsbsim returns np.matrix
def test_mass_balance_is_jsbsims():
    for name in ("c172p", "737", "f16"):
        mass = load_jsbsim(f"jsbsim:{name}").mass
        theirs = ref.mass_properties(name)
        assert mass.W == pytest.approx(theirs["W"], rel=1e-12)
        assert mass.cg == pytest.approx([theirs["cg_x"], theirs["cg_y"], theirs["cg_z"]], rel=1e-12, abs=1e-12)
        fdm = jsbsim.FGFDMExec(jsbsim.get_default_root_dir())
        fdm.set_debug_level(0)
        fdm.load_model(name)
        fdm.run_ic()
        J = np.asarray(fdm.get_mass_balance().get_J())
        assert mass.J == pytest.approx(J, rel=1e-12, abs=1e-9)
        # Phillips's products (7.2.20): the tensor's off-diagonals are -Ixy, -Ixz, -Iyz
        assert mass.inertia["Ixz"] == pytest.approx(-J[0, 2], rel=1e-12, abs=1e-12)


def test_overriding_a_point_mass_moves_weight_and_cg():
    full = load_jsbsim("jsbsim:c172p").mass
    names = list(full.masses)
    lighter = load_jsbsim("jsbsim:c172p", masses={names[0]: 0.0}).mass
    assert lighter.W == pytest.approx(full.W - full.masses[names[0]])
    assert not np.allclose(lighter.cg, full.cg)
    with pytest.raises(JSBSimError, match="no point mass or tank named 'nobody'"):
        load_jsbsim("jsbsim:c172p", masses={"nobody": 1.0})


def _nominal(force: JSBSimForces):
    W = force.aircraft.mass.W
    inputs = [150.0, 2.0, 8.0, 0.01, 0.02, -0.01, 0.0, 0.0, 0.0, 5000.0, 5000.0, 5000.0, 0.0,
              150.0, 2.0, 8.0, 0.0020482, 1097.1, W, 0.0, 0.05]
    controls = [0.01] * len(force.controls)
    params = [v.default for v in force.parameters if v.name not in ("rho", "a")]
    return force.aerodynamics()(inputs, controls, params)


def test_every_shipped_aircraft_imports_or_says_what_it_cannot_translate():
    imported, refused = [], {}
    for name in shipped_aircraft():
        try:
            force = JSBSimForces(load_jsbsim(f"jsbsim:{name}"))
        except JSBSimError as exc:
            refused[name] = str(exc)
            continue
        F, M = (np.array(v).ravel() for v in _nominal(force)[:2])
        assert np.all(np.isfinite(F)) and np.all(np.isfinite(M)), name
        imported.append(name)
    assert sorted(refused) == sorted(UNSUPPORTED)
    for name, message in refused.items():
        assert UNSUPPORTED[name] in message
        assert f"{name}.xml:" in message or ".xml:" in message        # the file and the line
        assert "\n" not in message
    assert len(imported) >= 50
    readme = (Path(__file__).resolve().parents[1] / "README.md").read_text()
    section = readme[readme.index("### Aircraft from JSBSim"):]
    assert f"{len(imported)} import" in section
    assert all(name in section for name in UNSUPPORTED)             # the README lists what does not


def test_the_imported_model_is_the_rigid_body_on_those_forces():
    model = aircraft_model("jsbsim:c172p")
    quat = aircraft_model("jsbsim:c172p", attitude="quaternion")
    assert model.control_names == ("de", "da", "dr", "T")
    assert {"rho", "a", "flap_pos_deg", "Ixy", "Iyz"} <= set(model.parameter_names)
    x = np.array([150.0, 2.0, 8.0, 0.01, 0.02, -0.01, 0.0, 0.0, -5000.0, 0.1, 0.05, 0.3])
    u = np.array([-0.02, 0.01, 0.0, 300.0])
    xdot = np.array(model.f(x, u, [v.default for v in model.parameters])).ravel()
    half = 0.5 * x[9:]
    cr, cp, cy = np.cos(half)
    sr, sp, sy = np.sin(half)
    e = [cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
         cr * cp * sy - sr * sp * cy]
    xq = np.concatenate([x[:9], e])
    xqdot = np.array(quat.f(xq, u, [v.default for v in quat.parameters])).ravel()
    assert xqdot[:9] == pytest.approx(xdot[:9], rel=1e-10, abs=1e-10)


def test_path_folder_and_name_are_the_same_aircraft():
    xml = jsbsim_root() / "aircraft" / "c172p" / "c172p.xml"
    for source in (xml, xml.parent, str(xml)):
        ac = load_jsbsim(source)
        assert ac.mass.W == load_jsbsim("jsbsim:c172p").mass.W
        assert ac.path == xml


# --- a small aircraft written here: closed forms and bad input ---------------------------

_MINI = """<?xml version="1.0"?>
<fdm_config name="mini" version="2.0">
  <metrics>
    <wingarea unit="FT2"> 100 </wingarea>
    <wingspan unit="FT"> 20 </wingspan>
    <chord unit="FT"> 5 </chord>
    <location name="AERORP" unit="IN"> <x> 110 </x> <y> 0 </y> <z> 10 </z> </location>
  </metrics>
  <mass_balance>
    <ixx unit="SLUG*FT2"> 1000 </ixx> <iyy unit="SLUG*FT2"> 2000 </iyy> <izz unit="SLUG*FT2"> 2800 </izz>
    <ixz unit="SLUG*FT2"> 50 </ixz>
    <emptywt unit="LBS"> 2000 </emptywt>
    <location name="CG" unit="IN"> <x> 100 </x> <y> 0 </y> <z> 0 </z> </location>
    <pointmass name="PILOT">
      <weight unit="LBS"> 200 </weight>
      <location unit="IN"> <x> 80 </x> <y> -12 </y> <z> 24 </z> </location>
    </pointmass>
  </mass_balance>
  <aerodynamics>
{aero}
  </aerodynamics>
</fdm_config>
"""

_LIFT = """    <axis name="LIFT">
      <function name="aero/force/lift">
        <product> <property>aero/qbar-psf</property> <property>metrics/Sw-sqft</property>
          <table> <independentVar lookup="row">aero/alpha-rad</independentVar>
            <tableData>
              -0.2  -1.0
               0.0   0.2
               0.2   1.4
               0.3   1.3
            </tableData>
          </table>
        </product>
      </function>
    </axis>"""


def _write(tmp_path, aero=_LIFT, text=None):
    path = tmp_path / "mini" / "mini.xml"
    path.parent.mkdir(exist_ok=True)
    path.write_text(text if text is not None else _MINI.replace("{aero}", aero))
    return path


def _state(force, u, w, rho=0.002):
    return force.aerodynamics()([u, 0.0, w, 0, 0, 0, 0, 0, 0, 1000.0, 1000.0, 1000.0, 0.0, u, 0.0, w, rho, 1100.0,
                                 2200.0, 0, 0],
                                [0.0, 0.0, 0.0], [])


def test_lift_table_moves_to_the_cg_as_r_cross_f(tmp_path):
    ac = load_jsbsim(_write(tmp_path))
    force = JSBSimForces(ac)
    u, w, rho = 200.0, 10.0, 0.002
    alpha = math.atan2(w, u)
    q = 0.5 * rho * (u * u + w * w)
    L = q * 100 * (0.2 + 1.2 / 0.2 * alpha)                          # the table, linear between 0 and 0.2
    F = np.array(_state(force, u, w, rho)[2]).ravel()
    assert F == pytest.approx([L * math.sin(alpha), 0.0, -L * math.cos(alpha)], rel=1e-12, abs=1e-9)
    # CG of empty + pilot (structural, in), the reference point from it in body axes (ft)
    cg = (2000 * np.array([100, 0, 0]) + 200 * np.array([80, -12, 24])) / 2200
    r = np.array([cg[0] - 110, 0 - cg[1], cg[2] - 10]) / 12
    M = np.array(_state(force, u, w, rho)[3]).ravel()
    assert M == pytest.approx(np.cross(r, F), rel=1e-12, abs=1e-9)
    # JSBSim clamps outside the table: α beyond 0.3 gives the end value
    F_high = np.array(_state(force, u, 0.5 * u)[2]).ravel()
    q_high = 0.5 * 0.002 * (u * u + 0.25 * u * u)
    assert np.hypot(F_high[0], F_high[2]) == pytest.approx(q_high * 100 * 1.3, rel=1e-12)


def test_smooth_tables_differ_between_breakpoints_and_agree_on_them(tmp_path):
    # the "difference measured": 4 breakpoints, cubic against JSBSim's linear
    path = _write(tmp_path)
    linear = JSBSimForces(load_jsbsim(path))
    cubic = JSBSimForces(load_jsbsim(path), table_method="cubic")
    u = 200.0
    on = [np.array(f_(u, 0.0)[2]).ravel() for f_ in (lambda *a: _state(linear, *a), lambda *a: _state(cubic, *a))]
    assert on[0] == pytest.approx(on[1], rel=1e-12)                   # α = 0 is a breakpoint
    w = u * math.tan(0.1)
    off = [np.array(_state(m, u, w)[2]).ravel() for m in (linear, cubic)]
    assert abs(off[0][2] - off[1][2]) > 1e-3 * abs(off[0][2])


def test_point_mass_inertia_is_the_parallel_axis_sum(tmp_path):
    mass = load_jsbsim(_write(tmp_path)).mass
    assert mass.W == 2200.0
    cg = (2000 * np.array([100.0, 0, 0]) + 200 * np.array([80.0, -12, 24])) / 2200
    assert mass.cg == pytest.approx(cg, rel=1e-14)
    def point(weight, r_struct):
        r = np.array([cg[0] - r_struct[0], r_struct[1] - cg[1], cg[2] - r_struct[2]]) / 12
        m = weight / 32.174049
        return m * (r @ r * np.eye(3) - np.outer(r, r))
    J0 = np.array([[1000, 0, 50], [0, 2000, 0], [50, 0, 2800]])
    J = J0 + point(2000, [100, 0, 0]) + point(200, [80, -12, 24])
    assert mass.J == pytest.approx(J, rel=1e-13)
    assert mass.inertia["Ixz"] == pytest.approx(-J[0, 2])


@pytest.mark.parametrize("aero, words", [
    (_LIFT.replace("<product>", "<frobnicate>").replace("</product>", "</frobnicate>"),
     ["mini.xml:", "<frobnicate>", "not supported"]),
    (_LIFT.replace("aero/qbar-psf", "aero/qbar-nonsense"), ["mini.xml:", "aero/qbar-nonsense", "not one the importer"]),
    (_LIFT.replace("0.2   1.4", "0.2   1.4  9.9"), ["mini.xml:", "two numbers per line"]),
    (_LIFT.replace("-0.2  -1.0\n", "").replace("0.0   0.2\n", "").replace("0.2   1.4\n", ""),
     ["mini.xml:", "breakpoint"]),
    (_LIFT.replace('name="LIFT"', 'name="UPWARD"'), ["mini.xml:", "unknown axis 'UPWARD'"]),
    (_LIFT.replace("1.3", "1.3\n 0.1 2.0"), ["mini.xml:", "must increase strictly"]),
])
def test_untranslatable_xml_is_one_line_naming_element_file_and_line(tmp_path, aero, words):
    with pytest.raises(JSBSimError) as info:
        JSBSimForces(load_jsbsim(_write(tmp_path, aero)))
    message = str(info.value)
    assert "\n" not in message
    for word in words:
        assert word in message


def test_the_line_number_is_the_elements(tmp_path):
    aero = _LIFT.replace("aero/qbar-psf", "aero/qbar-nonsense")
    path = _write(tmp_path, aero)
    line = next(i for i, text in enumerate(path.read_text().splitlines(), 1) if "qbar-nonsense" in text)
    with pytest.raises(JSBSimError, match=f"mini.xml:{line}: <property>"):
        JSBSimForces(load_jsbsim(path))


def test_bad_sources_are_one_line(tmp_path, monkeypatch):
    with pytest.raises(JSBSimError, match="no such file"):
        load_jsbsim(tmp_path / "missing.xml")
    with pytest.raises(JSBSimError, match="not a JSBSim aircraft: the root element is <plane>"):
        load_jsbsim(_write(tmp_path, text="<plane/>"))
    with pytest.raises(JSBSimError, match=r"mini.xml:3: not well-formed XML \(mismatched tag"):
        load_jsbsim(_write(tmp_path, text="<fdm_config>\n<metrics>\n</fdm_config>"))
    with pytest.raises(JSBSimError, match="no aircraft 'c999' in the jsbsim package"):
        load_jsbsim("jsbsim:c999")
    import importlib.util
    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec", lambda name, *a: None if name == "jsbsim" else real(name, *a))
    with pytest.raises(JSBSimError, match=r"pip install 'aerotraj\[jsbsim\]'"):
        aircraft_model("jsbsim:c172p")


def test_the_console_says_one_line_and_exits_2(tmp_path):
    import subprocess
    import sys
    path = _write(tmp_path, _LIFT.replace("aero/qbar-psf", "aero/qbar-nonsense"))
    run = subprocess.run([sys.executable, "-m", "aerotraj.cli", "trim", str(path), "--speed", "150"],
                         check=False, capture_output=True, text=True, timeout=120)
    assert run.returncode == 2
    assert "Traceback" not in run.stderr and len(run.stderr.strip().splitlines()) == 1
    assert "aero/qbar-nonsense" in run.stderr and "mini.xml:" in run.stderr


def test_propeller_induced_velocity_is_jsbsims_momentum_theory():
    """JSBSim flying with its engine running: the induced velocity of its thrust (c172p)."""
    fdm = jsbsim.FGFDMExec(jsbsim.get_default_root_dir())
    fdm.set_debug_level(0)
    fdm.load_model("c172p")
    fdm["ic/h-sl-ft"], fdm["ic/vt-fps"], fdm["ic/q-rad_sec"] = 4000.0, 150.0, 0.1
    fdm.run_ic()
    fdm["propulsion/set-running"] = -1
    fdm["fcs/throttle-cmd-norm"], fdm["fcs/mixture-cmd-norm"] = 0.8, 0.9
    for _ in range(600):
        fdm.run()
    fdm.suspend_integration()
    fdm.run()
    force = JSBSimForces(load_jsbsim("jsbsim:c172p"))
    x = {n: ca.SX.sym(n) for n in ("u", "v", "w", "p", "q", "r", "rho", "T")}
    induced = force._engine_properties(x, [x["T"]])["propulsion/engine/prop-induced-velocity_fps"]
    vi = ca.Function("vi", list(x.values()), [induced()])
    names = ["velocities/u-aero-fps", "velocities/v-aero-fps", "velocities/w-aero-fps", "velocities/p-aero-rad_sec",
             "velocities/q-aero-rad_sec", "velocities/r-aero-rad_sec", "atmosphere/rho-slugs_ft3",
             "propulsion/engine/thrust-lbs"]
    assert fdm["propulsion/engine/thrust-lbs"] > 100.0
    assert float(vi(*[fdm[n] for n in names])) == pytest.approx(fdm["propulsion/engine/prop-induced-velocity_fps"],
                                                                rel=1e-6)


@pytest.mark.parametrize("name, command", [("737", 0.7), ("f16", 0.35)])    # f16: 0.5 is military power
def test_turbine_thrust_and_its_moment_are_jsbsims(name, command):
    """JSBSim flying with its engines running at a throttle, spools settled, then held."""
    fdm = jsbsim.FGFDMExec(jsbsim.get_default_root_dir())
    fdm.set_debug_level(0)
    fdm.load_model(name)
    fdm["ic/h-sl-ft"], fdm["ic/vt-fps"] = 20000.0, 600.0
    fdm.run_ic()
    fdm["propulsion/set-running"] = -1
    engines = fdm.get_propulsion().get_num_engines()
    for i in range(engines):
        fdm[f"fcs/throttle-cmd-norm[{i}]"] = command
    for _ in range(1500):
        fdm.run()
    fdm.suspend_integration()
    fdm.run()
    tanks = {n: fdm[f"propulsion/tank[{n[4:]}]/contents-lbs"]            # the fuel burnt moved the CG
             for n in load_jsbsim(f"jsbsim:{name}").mass.masses if n.startswith("tank")}
    force = JSBSimForces(load_jsbsim(f"jsbsim:{name}", masses=tanks), thrust="engines")
    assert [c.name for c in force.controls] == ["de", "da", "dr", "throttle"]
    air = {"V": fdm["velocities/vt-fps"], "alpha": fdm["aero/alpha-rad"], "beta": fdm["aero/beta-rad"],
           "alphadot": 0.0, "betadot": 0.0, "p_aero": fdm["velocities/p-aero-rad_sec"],
           "q_aero": fdm["velocities/q-aero-rad_sec"], "r_aero": fdm["velocities/r-aero-rad_sec"],
           "h_agl": fdm["position/h-agl-ft"], "rho": fdm["atmosphere/rho-slugs_ft3"], "a": fdm["atmosphere/a-fps"]}
    inputs = _inputs(force, air, fdm["attitude/phi-rad"], fdm["attitude/theta-rad"], force.aircraft.mass.W,
                     fdm["position/h-sl-ft"], fdm["atmosphere/density-altitude"])
    params = [fdm[p] for p in force.parameter_properties.values()]
    throttle = fdm["fcs/throttle-pos-norm"]
    assert 0.69 < throttle < 0.71
    out = force.aerodynamics()(inputs, [0.0, 0.0, 0.0, throttle], params)
    thrust = sum(fdm[f"propulsion/engine[{i}]/thrust-lbs"] for i in range(engines))
    assert float(out[4][5]) == pytest.approx(thrust, rel=1e-9)
    F_T = np.array(out[0] - out[2]).ravel()
    M_T = np.array(out[1] - out[3]).ravel()
    F_j = np.array([fdm[f"forces/fb{a}-prop-lbs"] for a in "xyz"])
    M_j = np.array([fdm[f"moments/{a}-prop-lbsft"] for a in "lmn"])
    assert F_T == pytest.approx(F_j, rel=1e-9, abs=1e-6 * thrust)
    assert M_T == pytest.approx(M_j, rel=1e-9, abs=1e-6 * thrust)


def test_accelerations_behind_a_table_are_linear_and_a_square_is_refused():
    from aerotraj.model import ModelInputError
    from aerotraj.models.flight import solve_accelerations
    from aerotraj.tables import Table

    x, a = ca.SX.sym("x"), ca.SX.sym("a")
    table = Table("t", ([0.0, 1.0, 2.0],), [1.0, 3.0, 2.0], method="linear")
    solved = solve_accelerations(table(x) * a + x, a, "table")      # a = t(x) a + x
    f = ca.Function("f", [x], [solved])
    assert float(f(0.5)) == pytest.approx(0.5 / (1 - 2.0))
    with pytest.raises(ModelInputError, match="nonlinear in the accelerations"):
        solve_accelerations(table(x) * a**2 + x, a, "square")


def test_cl_squared_of_an_alphadot_lift_is_first_order_in_alphadot():
    """f22: the lift has α̇ terms and the drag reads cl-squared; the model is linear in α̇."""
    assert not JSBSimForces(load_jsbsim("jsbsim:c172p")).linearized_cl_squared
    force = JSBSimForces(load_jsbsim("jsbsim:f22"))
    assert force.linearized_cl_squared
    params = [v.default for v in force.parameters if v.name not in ("rho", "a")]

    def drag(function, wdot):
        inputs = [600.0, 0.0, 60.0, 0, 0, 0, 0, 0, wdot, 9000.0, 9000.0, 9000.0, 0.0, 600.0, 0.0, 60.0,
                  0.0018, 1100.0, force.aircraft.mass.W, 0, 0.1]
        return float(function(inputs, [0.0] * len(force.controls), params)[4][3])

    exact, model = force.aerodynamics(), force._model_function
    assert drag(model, 0.0) == drag(exact, 0.0)                        # steady: the same
    gaps = [drag(exact, w) - drag(model, w) for w in (20.0, 40.0)]
    assert gaps[0] != 0.0 and gaps[1] / gaps[0] == pytest.approx(4.0, rel=1e-3)   # second order
    assert "u" in aircraft_model("jsbsim:f22").state_names            # and it assembles
