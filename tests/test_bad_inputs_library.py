"""Bad inputs to the library, one row each, with the exact outcome expected (issue 9).

Every row is a realistic mistake -- ``None`` or text where a number goes, NaN and
infinities, empty or inverted ranges, names that do not exist, damaged files -- and the
exception type and a regular expression its message must match: the message names the
argument (or the file and line) and, where there is one, the fix. Nothing may come back
as NaN, a shorter flight or a CasADi assertion. The console's rows are in
tests/test_bad_inputs_console.py.
"""

import copy
import json
import math
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from aerotraj import export, frames, linearize
from aerotraj.aero.aircraft_data import AircraftData, AircraftDataError
from aerotraj.files import FileWriteError
from aerotraj.model import Guard, ModelInputError, Var, make_model
from aerotraj.models import ARROW_7_3_4, aircraft_model
from aerotraj.ocp import OptimalControlProblem, ProblemError
from aerotraj.simulate import Stop, simulate, simulate_batch
from aerotraj.trajectory import Trajectory
from aerotraj.trim import Level, TrimError

ROOT = Path(__file__).resolve().parents[1]
ARROW = ARROW_7_3_4.model()
X0 = ARROW_7_3_4.initial_state()
SX = ca.SX.sym("a")
NAVION_DATA = json.loads((ROOT / "aerotraj" / "data" / "navion.json").read_text())

CASES = []


def case(group, name, exc, pattern):
    """Register the decorated ``call(tmp_path)`` as one row."""
    def register(call):
        CASES.append(pytest.param(call, exc, pattern, id=f"{group}: {name}"))
        return call
    return register


def row(group, name, call, exc, pattern):
    CASES.append(pytest.param(lambda tmp: call(), exc, pattern, id=f"{group}: {name}"))


# ------------------------------------------------------------------------------- frames
NONE_MSG = r"must be a number, an array or a CasADi expression, got None"
LIST_MSG = r"is a list holding CasADi symbols; pass one CasADi matrix instead, e\.g\. casadi\.vertcat"
ZERO_Q = r"e must be a nonzero quaternion .*got all four components 0"
for fn, args, bad in [
    (frames.body_to_earth, (None, 0.0, 0.0), "phi"), (frames.body_to_earth, (0.0, None, 0.0), "theta"),
    (frames.earth_to_body, (0.0, 0.0, None), "psi"), (frames.aero_angles, (None, 1.0, 1.0), "u"),
    (frames.aero_angles, (1.0, 1.0, None), "w"), (frames.body_velocity, (None, 0.0, 0.0), "V"),
    (frames.gravity_body, (None, 0.0, 0.0), "W"), (frames.euler_rates, (0.0, 0.0, None, 0.0, 0.0), "p"),
    (frames.body_rates, (0.0, 0.0, 0.0, 0.0, None), "psi_dot"),
    (frames.euler_to_quaternion, (0.0, None, 0.0), "theta"),
    (frames.sideslip_analytic, (None, 0.1), "beta_e"), (frames.sideslip_experimental, (0.1, None), "alpha"),
    (frames.sideslip_derivative_analytic, (1.0, None, 0.1), "alpha"),
    (frames.sideslip_derivative_experimental, (None, 0.1, 0.1), "dC_dbeta_a"),
    (frames.quaternion_rates, ([1.0, 0, 0, 0], 0.0, None, 0.0), "q"),
]:
    row("frames", f"{fn.__name__} {bad}=None", lambda fn=fn, args=args: fn(*args), TypeError,
        rf"^{bad} {NONE_MSG}")
for fn, args, bad in [
    (frames.body_to_earth, ([SX], 0.0, 0.0), "phi"), (frames.earth_to_body, (0.0, [SX, 1.0], 0.0), "theta"),
    (frames.aero_angles, ([SX], 1.0, 1.0), "u"), (frames.gravity_body, (1.0, [SX], 0.0), "phi"),
    (frames.euler_rates, (0.0, [SX], 0.0, 0.0, 0.0), "theta"),
    (frames.euler_to_quaternion, (0.0, 0.0, (SX,)), "psi"),
]:
    row("frames", f"{fn.__name__} {bad}=[symbol]", lambda fn=fn, args=args: fn(*args), TypeError,
        rf"^{bad} {LIST_MSG}".replace("a list", "a (list|tuple)"))
for fn, e in [(frames.quaternion_to_euler, [0.0, 0.0, 0.0, 0.0]),
              (frames.quaternion_to_euler, ca.DM([0, 0, 0, 0])),
              (frames.quaternion_to_body_to_earth, np.zeros(4)),
              (frames.quaternion_normalize, [0, 0, 0, 0])]:
    row("frames", f"{fn.__name__} zero quaternion {type(e).__name__}", lambda fn=fn, e=e: fn(e),
        ValueError, ZERO_Q)
row("frames", "quaternion_rates zero quaternion", lambda: frames.quaternion_rates([0, 0, 0, 0], 1, 0, 0),
    ValueError, ZERO_Q)
row("frames", "quaternion_to_euler one zero column of three",
    lambda: frames.quaternion_to_euler(np.array([[1.0, 0.0, 0.5], [0, 0, 0.5], [0, 0, 0.5], [0, 0, 0.5]])),
    ValueError, r"nonzero quaternion .* at index \(1,\)")
row("frames", "quaternion_to_euler None component",
    lambda: frames.quaternion_to_euler([SX, 0.0, None, 0.0]), TypeError, rf"^e\[2\] {NONE_MSG}")
row("frames", "quaternion of 3 elements", lambda: frames.quaternion_to_euler([1.0, 0.0, 0.0]),
    ValueError, r"e must be a quaternion with 4 elements .* got shape \(3,\)")
row("frames", "quaternion as text", lambda: frames.quaternion_normalize("1,0,0,0"),
    TypeError, r"^e must be a number, an array .* got the text '1,0,0,0'")
row("frames", "angle as text", lambda: frames.body_to_earth("0.1", 0.0, 0.0),
    TypeError, r"^phi must be .* got the text '0\.1'; pass float\('0\.1'\) if it is a number")
row("frames", "angle as a dict", lambda: frames.gravity_body(1.0, {"phi": 0}, 0.0),
    TypeError, r"^phi must be a number, an array of numbers or a CasADi expression, got dict")
row("frames", "complex angle", lambda: frames.body_to_earth(0.0, 1j, 0.0),
    TypeError, r"^theta must be a number, an array of numbers .* got complex")
row("frames", "negative airspeed", lambda: frames.body_velocity(-1.0, 0.0, 0.0),
    ValueError, r"V must be a non-negative airspeed, got -1\.0")
row("frames", "experimental sideslip beyond 90 deg",
    lambda: frames.body_velocity(100.0, 0.0, 2.0, "experimental"), ValueError, r"\|beta\| <= pi/2, got 2\.0")
row("frames", "analytic pair of mixed signs", lambda: frames.sideslip_experimental(0.1, 2.0),
    ValueError, r"alpha and beta_a \(analytic sideslip\) must both lie within")
row("frames", "unknown sideslip kind", lambda: frames.aero_angles(1.0, 0.0, 0.0, "stability"),
    ValueError, r"sideslip must be 'analytic' or 'experimental', got 'stability'")

# ------------------------------------------------------------------------------- trajectory files
GOOD = Trajectory("t", [0.0, 0.5, 1.0], {"x": [0.0, 1.25, 2.5]}, units={"t": "s", "x": "ft"},
                  meta={"case": "table"})


def _written_csv(tmp):
    path = tmp / "flight.csv"
    GOOD.to_csv(path)
    return path, path.read_text()


def csv_case(name, edit, pattern):
    @case("trajectory", name, ValueError, pattern)
    def call(tmp):
        path, text = _written_csv(tmp)
        data = edit(text)
        (path.write_bytes if isinstance(data, bytes) else path.write_text)(data)
        return Trajectory.read_csv(path)


def _drop_lines(text, n):
    return "".join(text.splitlines(keepends=True)[:-n])


csv_case("CSV cut after the last row", lambda t: _drop_lines(t, 1),
         r"flight\.csv: no '# end' row after the data \(3 of 3 rows present\), so the file was cut short")
csv_case("CSV cut at a line boundary", lambda t: _drop_lines(t, 2),
         r"flight\.csv: no '# end' row .*\(2 of 3 rows present\)")
csv_case("CSV cut inside the last number", lambda t: t[:t.index("2.5") + 2],
         r"flight\.csv, line 8: the last line has no line end, so the file was cut short")
csv_case("CSV cut inside the header", lambda t: t[:30],
         r"flight\.csv, line \d: the last line has no line end")
csv_case("CSV with a row fewer than counted", lambda t: t.replace("0.5,1.25\n", ""),
         r"flight\.csv: 2 data rows, but the '# rows:' row says 3")
csv_case("CSV with a missing value", lambda t: t.replace("0.5,1.25", "0.5,"),
         r"flight\.csv, line 7: '' is not a number")
csv_case("CSV with a word for a value", lambda t: t.replace("1.25", "n/a"),
         r"flight\.csv, line 7: 'n/a' is not a number")
csv_case("CSV with a padded value", lambda t: t.replace("1.25", " 1.25"),
         r"flight\.csv, line 7: ' 1\.25' is not a number")
csv_case("CSV with an underscore number", lambda t: t.replace("1.25", "1_25"),
         r"flight\.csv, line 7: '1_25' is not a number")
csv_case("CSV with too many values", lambda t: t.replace("0.5,1.25", "0.5,1.25,3"),
         r"flight\.csv, line 7: 3 values, but the header names 2 columns")
csv_case("CSV with malformed meta", lambda t: t.replace('# meta: {"case": "table"}', '# meta: {"case": '),
         r"flight\.csv, line 4: malformed meta JSON \(Expecting value at column 18\)")
csv_case("CSV meta not an object", lambda t: t.replace('# meta: {"case": "table"}', "# meta: [1, 2]"),
         r"flight\.csv, line 4: meta must be a JSON object, got list")
csv_case("CSV with malformed descriptions", lambda t: t.replace("# descriptions: {", "# descriptions: {{"),
         r"flight\.csv, line 3: malformed descriptions JSON")
csv_case("CSV with a unit missing", lambda t: t.replace("# units: s,ft", "# units: s"),
         r"flight\.csv, line 2: 1 units, but the header names 2 columns")
csv_case("CSV with a bad row count", lambda t: t.replace("# rows: 3", "# rows: three"),
         r"flight\.csv, line 5: the row count must be a whole number, got 'three'")
csv_case("CSV with text after the end", lambda t: t + "4,5\n",
         r"flight\.csv, line 10: text after the '# end' row")
csv_case("CSV with non-UTF-8 bytes", lambda t: t.encode().replace(b"1.25", b"1.2\xff"),
         r"flight\.csv, line 7: not UTF-8 text \(byte 0xff")
csv_case("CSV with a repeated column", lambda t: t.replace("t,x", "x,x", 1),
         r"flight\.csv: the header repeats x")
csv_case("CSV with a non-monotonic grid", lambda t: t.replace("0.5,1.25", "1.5,1.25"),
         r"flight\.csv: grid must be strictly monotonic")
csv_case("empty CSV", lambda t: "", r"flight\.csv: empty file, expected a header row of names")
csv_case("CSV that is binary", lambda t: b"\x89PNG\r\n\x1a\n\x00\x00",
         r"flight\.csv, line 1: not UTF-8 text")


def json_case(name, edit, pattern):
    @case("trajectory", name, ValueError, pattern)
    def call(tmp):
        path = tmp / "flight.json"
        GOOD.to_json(path)
        text = edit(path.read_text())
        (path.write_bytes if isinstance(text, bytes) else path.write_text)(text)
        return Trajectory.from_json(path)


def _set(key, value):
    def edit(text):
        data = json.loads(text)
        target = data
        for k in key[:-1]:
            target = target[k]
        target[key[-1]] = value
        return json.dumps(data)
    return edit


json_case("JSON with null in a signal", _set(("signals", "x", 1), None),
          r"flight\.json: signals\['x'\]\[1\] is null, not a number \(a missing value is not read as NaN")
json_case("JSON with null in the grid", _set(("grid", 2), None), r"flight\.json: grid\[2\] is null")
json_case("JSON with text in a signal", _set(("signals", "x", 0), "0"),
          r"flight\.json: signals\['x'\]\[0\] is \"0\", not a number")
json_case("JSON with a boolean in a signal", _set(("signals", "x", 0), True),
          r"signals\['x'\]\[0\] is true, not a number")
json_case("JSON with a nested list", _set(("signals", "x", 0), [1.0]),
          r"signals\['x'\]\[0\] is \[1\.0\], not a number")
json_case("JSON signals not an object", _set(("signals",), [1, 2]),
          r"flight\.json: trajectory data 'signals' must map names to lists of numbers, got list")
json_case("JSON meta not an object", _set(("meta",), "text"),
          r"flight\.json: trajectory data 'meta' must be an object \(dict\), got str")
json_case("JSON cut short", lambda t: t[:-7],
          r"flight\.json, line 1: not a complete JSON trajectory .* was the file cut short\?")
json_case("JSON not an object", lambda t: "[1, 2, 3]",
          r"flight\.json: trajectory data must be a JSON object \(dict\), got list")
json_case("JSON lacking the grid", lambda t: json.dumps({k: v for k, v in json.loads(t).items() if k != "grid"}),
          r"flight\.json: trajectory data lacks grid")
json_case("JSON signal of another length", _set(("signals", "x"), [1.0, 2.0]),
          r"flight\.json: signal 'x' must be a 1-D array of 3 values like grid")
json_case("JSON with non-UTF-8 bytes", lambda t: t.encode().replace(b"table", b"t\xe9ble"),
          r"flight\.json, line 1: not UTF-8 text \(byte 0xe9")


row("trajectory", "None in a signal", lambda: Trajectory("t", [0.0, 1.0], {"x": [1.0, None]}), ValueError,
    r"signal 'x'\[1\] is None, not a number \(a missing value is not read as NaN")
row("trajectory", "None in the grid", lambda: Trajectory("t", [0.0, None], {}), ValueError,
    r"grid\[1\] is None, not a number")


@case("trajectory", "CSV write into a missing folder", FileWriteError,
      r"cannot write '.*no/such/flight\.csv': the directory '.*no/such' does not exist")
def _(tmp):
    GOOD.to_csv(tmp / "no" / "such" / "flight.csv")


@case("trajectory", "JSON write below a regular file", FileWriteError, r"cannot write '.*file/flight\.json'")
def _(tmp):
    (tmp / "file").write_text("")
    GOOD.to_json(tmp / "file" / "flight.json")


# ------------------------------------------------------------------------------- make_model
def _model(**kw):
    args = dict(states=[Var("x", "m"), Var("v", "m/s")], controls=[Var("a", "m/s^2")],
                build=lambda s: {"x": s["v"], "v": s["a"]})
    args.update(kw)
    return lambda: make_model("mm", **args)


MX = ca.MX.sym("v")
for name, kw, pattern in [
    ("MX rate", dict(build=lambda s: {"x": MX, "v": s["a"]}),
     r"the rate of 'x' is a casadi\.MX expression, but a model is an SX expression: write it with .*sym\['name'\]"),
    ("missing rate", dict(build=lambda s: {"x": s["v"]}),
     r"no rate given for states \['v'\]; build must return a rate for every state, e\.g\. \{'v': sym\[\.\.\.\]\}"),
    ("rate of a non-state", dict(build=lambda s: {"x": s["v"], "v": s["a"], "vv": 0.0}),
     r"build gives a rate for 'vv', which is not a state\. .*Did you mean 'v'\?.* Add Var\('vv'\) to states="),
    ("typo in sym", dict(build=lambda s: {"x": s["vel"], "v": s["a"]}),
     r"build\(sym\) asks for sym\['vel'\]: unknown variable 'vel'\..* Declare it as a state, control or parameter"),
    ("symbol made outside build", dict(build=lambda s: {"x": ca.SX.sym("v"), "v": s["a"]}),
     r"the rate of 'x' uses a symbol 'v' that is not sym\['v'\] \(made outside build with the same name\)"),
    ("undeclared symbol", dict(build=lambda s: {"x": s["v"], "v": ca.SX.sym("g")}),
     r"uses a symbol 'g' that make_model did not create .*declare 'g' as a state, control or parameter"),
    ("state as a string", dict(states=["x", Var("v")]),
     r"states must be Var objects, got the string 'x': write Var\('x', 'unit', 'description'\)"),
    ("name not an identifier", dict(states=[Var("x f"), Var("v")]),
     r"states: the name 'x f' is not an identifier"),
    ("build returns a list", dict(build=lambda s: [s["v"], s["a"]]),
     r"build\(sym\) must return the rates \{state name: expression\} or \(rates, outputs, guards\), got list"),
    ("vector rate", dict(build=lambda s: {"x": ca.vertcat(s["v"], s["v"]), "v": s["a"]}),
     r"the rate of 'x' must be a scalar expression, got shape \(2, 1\)"),
    ("rate as text", dict(build=lambda s: {"x": "v", "v": s["a"]}),
     r"the rate of 'x' must be an SX expression of sym\[\.\.\.\] or a number, got str"),
    ("output not a pair", dict(build=lambda s: ({"x": s["v"], "v": s["a"]}, [s["v"]], [])),
     r"outputs must be \(Var, expression\) pairs"),
    ("MX guard", dict(build=lambda s: ({"x": s["v"], "v": s["a"]}, [], [Guard("g", MX, "no")])),
     r"guard 'g' is a casadi\.MX expression, but a model is an SX expression"),
    ("build not callable", dict(build={"x": 1.0}), r"build must be a function build\(sym\) -> rates, got dict"),
]:
    row("make_model", name, _model(**kw), ModelInputError, pattern)
row("make_model", "duplicate names", _model(controls=[Var("x")], build=lambda s: {"x": s["v"], "v": 0.0}),
    ValueError,
    r"duplicate variable names in model 'mm': \['x'\]")
row("make_model", "rate depends on time", _model(build=lambda s: {"x": s["t"], "v": s["a"]}), ValueError,
    r"rhs must not depend on the independent variable")


# ------------------------------------------------------------------------------- OptimalControlProblem
def integrator():
    return make_model("di", states=[Var("x", "m"), Var("v", "m/s")], controls=[Var("a", "m/s^2")],
                      build=lambda s: {"x": s["v"], "v": s["a"]})


def ocp_row(name, statement, pattern, exc=ProblemError):
    def call():
        ocp = OptimalControlProblem(integrator(), intervals=4)
        statement(ocp)
        return ocp.build().solve()
    row("ocp", name, call, exc, pattern)


ocp_row("final equals=inf", lambda o: o.final("x", equals=math.inf),
        r"final condition 'x': equals=inf is no value to reach; give a finite number, or lower=/upper=")
ocp_row("initial equals=-inf", lambda o: o.initial("v", equals=-math.inf), r"initial condition 'v': equals=-inf")
ocp_row("initial_state of inf", lambda o: o.initial_state({"x": math.inf}), r"initial condition 'x': equals=inf")
ocp_row("final equals=NaN", lambda o: o.final("x", equals=math.nan),
        r"final condition 'x' equals value is NaN")
ocp_row("bound lower > upper", lambda o: o.bound("a", lower=2.0, upper=1.0),
        r"path bound 'a': lower 2\.0 exceeds upper 1\.0")
ocp_row("final lower > upper", lambda o: o.final("v", lower=1.0, upper=0.0),
        r"final condition 'v': lower 1\.0 exceeds upper 0\.0")
ocp_row("bound lower=+inf", lambda o: o.bound("a", lower=math.inf),
        r"path bound 'a': lower=inf admits no value; leave lower out for no bound")
ocp_row("bound upper=-inf", lambda o: o.bound("a", upper=-math.inf), r"path bound 'a': upper=-inf admits no value")
ocp_row("bound lower NaN", lambda o: o.bound("a", lower=math.nan), r"path bound 'a' lower value is NaN")
ocp_row("bound lower > upper through expressions",
        lambda o: o.bound("x", lower=o.variable("c", guess=0.0) + 1.0, upper=o["c"]),
        r"path bound 'x': lower \(c\+1\) exceeds upper c \(by 1\.0\)")
ocp_row("final between two parameters in the wrong order",
        lambda o: o.final("x", lower=2 * o.parameter("D", 1.0), upper=o["D"] + o["D"] - 0.5),
        r"final condition 'x': lower .* exceeds upper .*\(by 0\.5\)")
ocp_row("bound with no side", lambda o: o.bound("a"), r"path bound 'a': give equals=, lower= or upper=")
ocp_row("equals and lower together", lambda o: o.final("x", equals=1.0, lower=0.0),
        r"final condition 'x': give either equals= or lower=/upper=, not both")
ocp_row("bound as text", lambda o: o.bound("a", lower="low"),
        r"path bound 'a' lower value must be a number or an SX expression, got 'low'")
ocp_row("bound on an unknown name", lambda o: o.bound("acc", upper=1.0),
        r"unknown name 'acc'\..*Known names:")
ocp_row("span end before start", lambda o: o.span(1.0, 0.0),
        r"span: the end must exceed the start, got span\(1, 0\) \(length -1\.0\)")
ocp_row("empty span", lambda o: o.span(2.0, 2.0), r"span: the end must exceed the start")
ocp_row("infinite span", lambda o: o.span(0.0, math.inf), r"span end must be finite, got inf")
ocp_row("span NaN", lambda o: o.span(math.nan, 1.0), r"span start is NaN")
ocp_row("span end below a free start", lambda o: o.span(o.variable("t0", guess=0.0), o["t0"] - 1.0),
        r"span: the end must exceed the start, got span\(t0, \(t0-1\)\) \(length -1\.0\)")
ocp_row("span on a state", lambda o: o.span(0.0, o["x"]),
        r"span end may depend only on parameters and decision variables")
ocp_row("variable guess NaN", lambda o: o.variable("T", guess=math.nan),
        r"variable 'T' guess must be a finite number, got nan")
ocp_row("variable guess inf", lambda o: o.variable("T", guess=math.inf),
        r"variable 'T' guess must be a finite number, got inf")
ocp_row("variable lower > upper", lambda o: o.variable("T", guess=1.0, lower=2.0, upper=1.0),
        r"variable 'T': lower 2\.0 exceeds upper 1\.0")
ocp_row("variable guess outside", lambda o: o.variable("T", guess=5.0, upper=1.0),
        r"variable 'T': guess 5\.0 is outside its bounds \[-inf, 1\.0\]")
ocp_row("variable lower=+inf", lambda o: o.variable("T", guess=1.0, lower=math.inf),
        r"variable 'T': lower=inf, upper=inf admit no value")
ocp_row("variable guess as text", lambda o: o.variable("T", guess="1 s"),
        r"variable 'T' guess must be a number, got '1 s'")
ocp_row("variable guess None", lambda o: o.variable("T", guess=None), r"variable 'T' guess must be a number, got None")
ocp_row("parameter value NaN", lambda o: o.parameter("D", math.nan),
        r"parameter 'D' value must be a finite number, got nan")
ocp_row("parameter value inf", lambda o: o.parameter("D", -math.inf),
        r"parameter 'D' value must be a finite number, got -inf")
ocp_row("parameter value as text", lambda o: o.parameter("D", "one"),
        r"parameter 'D' value must be a number, got 'one'")
ocp_row("parameter name taken", lambda o: o.parameter("x", 1.0), r"name 'x' is already used by the model")
ocp_row("name not an identifier", lambda o: o.variable("final time", guess=1.0),
        r"name must be an identifier string, got 'final time'")
ocp_row("initial_state not a mapping", lambda o: o.initial_state([0.0, 0.0]),
        r"initial_state takes a mapping of state names to values, e\.g\. \{'x': 0\.0\}, got list")
ocp_row("initial_state unknown state", lambda o: o.initial_state({"y": 0.0}), r"unknown state 'y'")
ocp_row("no span", lambda o: None, r"no span: call span\(start, end\)")
ocp_row("second objective", lambda o: (o.minimize(terminal="x"), o.maximize(terminal="v")),
        r"the objective is already stated by minimize\(\.\.\.\); a problem has one objective")
ocp_row("objective of an unknown name", lambda o: o.minimize(terminal="xx"), r"unknown name 'xx'")
ocp_row("no fixed initial state, no guess",
        lambda o: (o.span(0.0, 1.0), o.initial("x", equals=0.0), o.minimize(terminal="x")),
        r"no initial guess: the initial conditions do not fix every state, .*pass guess= to solve\(\) .*"
        r"solve\(guess=\{'x': \.\.\., 'v': \.\.\.\}\)")
ocp_row("symbol of another model",
        lambda o: (o.span(0.0, 1.0), o.initial_state({"x": 0.0, "v": 0.0}), o.minimize(terminal=ca.SX.sym("x"))),
        r"terminal cost uses the symbol x that belongs neither to the model nor to this problem")
def _solve_row(name, solve, pattern):
    def call():
        ocp = OptimalControlProblem(integrator(), intervals=4)
        D = ocp.parameter("D", 1.0)
        T = ocp.variable("T", guess=1.0, lower=0.1, upper=5.0)
        ocp.span(0.0, T)
        ocp.initial_state({"x": 0.0, "v": 0.0})
        ocp.final("x", equals=D)
        ocp.bound("a", lower=-1.0, upper=1.0)
        ocp.minimize(terminal=T)
        return solve(ocp.build())
    row("ocp solve", name, call, ProblemError, pattern)


_solve_row("parameter NaN", lambda s: s.solve({"D": math.nan}), r"parameter 'D' .*has no finite value \(nan\)")
_solve_row("parameter as text", lambda s: s.solve({"D": "far"}), r"parameter 'D' must be a number, got 'far'")
_solve_row("unknown parameter", lambda s: s.solve({"DD": 1.0}),
           r"unknown parameter 'DD'; parameters of this problem: D")
_solve_row("decision guess NaN", lambda s: s.solve(guess={"T": math.nan}),
           r"guess of decision 'T' must be finite, got nan")
_solve_row("state guess as text", lambda s: s.solve(guess={"x": "a"}), r"guess of 'x' must be a number, got 'a'")
_solve_row("control guess as text", lambda s: s.solve(guess={"a": "full"}),
           r"guess of 'a' must be a number, got 'full'")
_solve_row("guess callable not vectorised", lambda s: s.solve(guess={"x": lambda t: [1.0, 2.0]}),
           r"guess of 'x': the callable returned shape \(2,\) for 17 values of t; it must be vectorised")
_solve_row("guess callable NaN", lambda s: s.solve(guess={"x": lambda t: np.where(t > 0.5, np.nan, t)}),
           r"guess of 'x' is not finite at t = 0\.5")
_solve_row("guess of an unknown name", lambda s: s.solve(guess={"y": 0.0}),
           r"guess names 'y', which is neither a decision variable nor a state or control")
_solve_row("bounds inverted", lambda s: s.solve(bounds={"T": (2.0, 1.0)}),
           r"bounds of 'T': lower 2\.0 must be below upper 1\.0")
_solve_row("bounds of an unknown decision", lambda s: s.solve(bounds={"TT": (0.0, 1.0)}),
           r"bounds given for 'TT', which is not a decision variable; decisions: T")
_solve_row("unknown solver", lambda s: s.solve(solver="snopt"),
           r"solver must be one of 'ipopt', 'newton', 'auto', got 'snopt'")

row("ocp", "intervals=True", lambda: OptimalControlProblem(integrator(), intervals=True), ProblemError,
    r"intervals must be a positive integer, got True")
row("ocp", "intervals=0", lambda: OptimalControlProblem(integrator(), intervals=0), ProblemError,
    r"intervals must be a positive integer, got 0")
row("ocp", "mesh with NaN", lambda: OptimalControlProblem(integrator(), mesh=[0.0, math.nan, 1.0]),
    ProblemError, r"mesh must be increasing fractions of the span from 0\.0 to 1\.0")
row("ocp", "mesh as text", lambda: OptimalControlProblem(integrator(), mesh="uniform"), ProblemError,
    r"mesh must be an array of numbers, got 'uniform'")
row("ocp", "control degree above the collocation degree",
    lambda: OptimalControlProblem(integrator(), degree=2, control_degree=3), ProblemError,
    r"control_degree must be an integer from 0 .* to the collocation degree 2, got 3")
row("ocp", "model not a Model", lambda: OptimalControlProblem("bead"), ProblemError,
    r"model must be an aerotraj Model, got str")

# ------------------------------------------------------------------------------- simulate
for name, kw, pattern in [
    ("span NaN", dict(span=math.nan), r"span: the final value must be finite, got nan"),
    ("span backwards", dict(span=-1.0), r"span: the run from t = 0 to -1 is empty or backwards"),
    ("no span", dict(), r"span: give the final value of t \[s\]"),
    ("grid of one point", dict(span=1.0, grid=1), r"grid: at least 2 output points are needed, got 1"),
    ("negative rtol", dict(span=1.0, rtol=-1.0), r"rtol must be a positive finite number, got -1"),
    ("unknown method", dict(span=1.0, method="rk4"), r"method must be one of 'adams', 'bdf', got 'rk4'"),
    ("max_steps 0", dict(span=1.0, max_steps=0), r"max_steps must be a positive integer, got 0"),
    ("controls for a model without", dict(span=1.0, u={"de": 0.1}),
     r"u: model 'projectile \(7\.3\.35\)' has no controls; leave u out"),
    ("unknown parameter", dict(span=1.0, p={"K9": 1.0}), r"p: unknown parameter 'K9'\. Known parameters: g,"),
    ("NaN parameter", dict(span=1.0, p={"K0": math.nan}), r"p: parameter 'K0' is not finite \(nan\)"),
    ("stop on an unknown signal", dict(span=1.0, stop=Stop("zz", 0.0, 1)),
     r"stop: 'zz = 0 \(ascending\)' is on unknown signal 'zz'"),
]:
    row("simulate", name, lambda kw=kw: simulate(ARROW, X0, **kw), ModelInputError, pattern)
for name, x0, pattern in [
    ("state missing", {"u": 210.0}, r"x0: state 'w' \[ft/s\] .* has no value: give it by name"),
    ("unknown state", {**X0, "uu": 1.0}, r"x0: unknown state 'uu'\. Did you mean 'u'\?"),
    ("NaN state", {**X0, "u": math.nan}, r"x0: state 'u' is not finite \(nan\)"),
    ("state as text", {**X0, "u": "fast"}, r"x0: state 'u' must be a number, got 'fast'"),
]:
    row("simulate", name, lambda x0=x0: simulate(ARROW, x0, span=1.0), ModelInputError, pattern)
row("simulate", "batch arrays of different lengths",
    lambda: simulate_batch(ARROW, {**X0, "u": [200.0, 210.0], "theta": [0.1, 0.2, 0.3]}, span=1.0),
    ModelInputError, r"x0: the per-flight arrays have different lengths")

# ------------------------------------------------------------------------------- trim, linearize, export
row("trim", "NaN airspeed", lambda: Level(V=math.nan, h=0.0), TrimError, r"Level\.V must be finite, got nan")
row("trim", "negative airspeed", lambda: Level(V=-10.0, h=0.0), TrimError,
    r"Level\.V must be a positive airspeed, got -10")
row("trim", "airspeed as text", lambda: Level(V="fast", h=0.0), TrimError, r"Level\.V must be a number, got 'fast'")
row("linearize", "unknown output", lambda: linearize(ARROW, x=X0, outputs=["nope"]), ModelInputError,
    r"outputs: 'nope' is not a state, control or output of model 'projectile \(7\.3\.35\)'; choose from u, w")
row("linearize", "state missing", lambda: linearize(ARROW, x={"u": 1.0}), ModelInputError,
    r"state 'w' \[ft/s\] .* has no value: give it by name")

_LIN = []


def arrow_lin():
    if not _LIN:
        _LIN.append(linearize(ARROW, x=X0))
    return _LIN[0]


row("export", "unknown format", lambda: export.export(arrow_lin(), "/tmp", formats=["mat"]), ValueError,
    r"unknown export format 'mat'; choose from c, casadi, npz, json, matlab")
row("export", "unknown format as a string", lambda: export.export(arrow_lin(), "/tmp", formats="pdf"),
    ValueError, r"unknown export format 'pdf'")
row("export", "no formats", lambda: export.export(arrow_lin(), "/tmp", formats=[]), ValueError,
    r"formats is empty; choose from c, casadi")
row("export", "formats not a sequence", lambda: export.export(arrow_lin(), "/tmp", formats=3), TypeError,
    r"formats must be a format name or a sequence of them")


def under_file(tmp, writer, name):
    (tmp / "file").write_text("")
    return writer(arrow_lin(), tmp / "file" / name)


for writer, name in [(export.save_npz, "m.npz"), (export.save_json, "m.json"),
                     (export.save_matlab, "m.m"), (export.save_casadi, "m.casadi")]:
    @case("export", f"{writer.__name__} below a regular file", FileWriteError,
          r"cannot write '.*file': it exists and is not a directory")
    def _(tmp, writer=writer, name=name):
        under_file(tmp, writer, name)


@case("export", "export_c below a regular file", FileWriteError, r"cannot write '.*file/c'")
def _(tmp):
    (tmp / "file").write_text("")
    export.export(arrow_lin(), tmp / "file" / "c", formats="c")


@case("export", "load_npz of text", ValueError,
      r"foreign\.npz: not a linear model file; expected an \.npz archive written by aerotraj\.export\.save_npz")
def _(tmp):
    (tmp / "foreign.npz").write_text("A = [1 2; 3 4]")
    export.load_npz(tmp / "foreign.npz")


@case("export", "load_npz of a plain .npy", ValueError, r"a single ndarray array, not a linear model file")
def _(tmp):
    with (tmp / "a.npz").open("wb") as fh:
        np.save(fh, np.ones(3))
    export.load_npz(tmp / "a.npz")


@case("export", "load_npz of another archive", ValueError, r"not an aerotraj linear model file, missing A, B")
def _(tmp):
    with (tmp / "a.npz").open("wb") as fh:
        np.savez(fh, weights=np.ones(3))
    export.load_npz(tmp / "a.npz")


@case("export", "load_json cut short", ValueError,
      r"m\.json, line \d+: not complete JSON .* expected the JSON written by aerotraj\.export\.save_json")
def _(tmp):
    path = export.save_json(arrow_lin(), tmp / "m.json")
    path.write_text(path.read_text()[:-40])
    export.load_json(path)


@case("export", "load_json of a list", ValueError, r"m\.json: not an aerotraj linear model: expected a JSON object")
def _(tmp):
    (tmp / "m.json").write_text("[1, 2]")
    export.load_json(tmp / "m.json")


@case("export", "load_json of another format", ValueError, r"not an aerotraj linear model \(format")
def _(tmp):
    (tmp / "m.json").write_text('{"format": "dymos"}')
    export.load_json(tmp / "m.json")


# ------------------------------------------------------------------------------- aircraft data
def _edited(path, value):
    data = copy.deepcopy(NAVION_DATA)
    keys = path.split(".")
    target = data
    for k in keys[:-1]:
        target = target[k]
    if value is KeyError:
        del target[keys[-1]]
    else:
        target[keys[-1]] = value
    return data


for path, value, pattern in [
    ("geometry.S", -1.0, r"t\.json: geometry\.S: must be > 0, got -1"),
    ("mass.W", 0.0, r"t\.json: mass\.W: must be > 0, got 0"),
    ("units", "metric", r"t\.json: units: got 'metric'; use one of 'english', 'si'"),
    ("coefficients.CL_foo", 1.0, r"t\.json: coefficients\.CL_foo: unknown key; did you mean"),
    ("mass.Ixx", "big", r"t\.json: mass\.Ixx: expected a number, got 'big'; write a plain JSON number"),
    ("reference.rho", math.nan, r"t\.json: reference\.rho: expected a finite number, got nan"),
    ("sideslip", "sideways", r"t\.json: sideslip: got 'sideways'; use one of 'experimental', 'analytic'"),
    ("geometry", KeyError, r"t\.json: geometry: missing required key; add it"),
    ("mass.Ixz", 5000.0, r"t\.json: mass\.Ixz: inertia tensor not positive definite"),
    ("g", -32.2, r"t\.json: g: must be > 0, got -32\.2"),
]:
    row("aircraft data", f"{path}={value!r}",
        lambda path=path, value=value: AircraftData.from_dict(_edited(path, value), origin="t.json"),
        AircraftDataError, pattern)

# ------------------------------------------------------------------------------- models
row("models", "unknown aircraft", lambda: aircraft_model("boeing"), FileNotFoundError,
    r"no aircraft data file 'boeing', and not a built-in name \(navion\)")
row("models", "unknown attitude", lambda: aircraft_model("navion", attitude="dcm"), ValueError,
    r"attitude must be one of 'euler', 'quaternion', got attitude='dcm'")
row("models", "with_independent of an unknown state", lambda: ARROW.with_independent("range"),
    KeyError, r"unknown state 'range'\. Known states: u, w, q, x_f, z_f, theta")
row("models", "fix an unknown parameter", lambda: ARROW.fix(K9=1.0), ModelInputError,
    r"unknown parameter 'K9'\. Known parameters: g, V_wx")
row("models", "Model.check NaN state", lambda: ARROW.check({**X0, "u": math.nan}), ModelInputError,
    r"state 'u' is not finite")


@pytest.mark.parametrize("call, exc, pattern", CASES)
def test_bad_input_gives_the_expected_error(call, exc, pattern, tmp_path):
    with pytest.raises(exc, match=pattern) as info:
        result = call(tmp_path)
        pytest.fail(f"no error; returned {result!r:.200}")
    assert "assertion" not in str(info.value).lower(), str(info.value)     # never CasADi's own check


def test_the_table_holds_at_least_100_cases():
    assert len(CASES) >= 100, len(CASES)
