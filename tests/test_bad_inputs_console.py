"""Bad console inputs (issue 9): a table of exact outcomes, and property tests of the parsing.

Each row runs the console in-process through :func:`aerotraj.cli.main` and checks the
exit status (0 answer, 1 no answer, 2 bad input), a regular expression of the one line
on stderr (of the output for status 0) and that no traceback is printed. The signals,
pipes and file cases that need a real process are in ``test_cli_files.py``. The property
tests feed random text and numbers to every numeric option: a traceback or any status
outside {0, 1, 2} fails them.
"""

import contextlib
import io
import math
import re

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from aerotraj import __version__, cli

#: Every numeric option of every command, with the arguments that come before it.
NUMERIC = {
    ("arrow",): ["--V0", "--theta0", "--range"],
    ("bow-elevation",): ["--range", "--target-height", "--speed", "--wind"],
    ("max-range",): ["--target-height", "--speed", "--wind"],
    ("trim", "navion"): ["--speed", "--altitude", "--gamma", "--bank", "--turn-rate", "--load-factor", "--beta"],
    ("linearize", "navion"): ["--speed", "--altitude", "--gamma", "--bank", "--turn-rate", "--load-factor",
                              "--beta"],
}
#: Options that must be greater than zero.
POSITIVE = [("arrow", "--V0"), ("arrow", "--range"), ("bow-elevation", "--range"), ("bow-elevation", "--speed"),
            ("max-range", "--speed"), ("trim", "--speed"), ("linearize", "--speed")]
COMMANDS = {"arrow": ["arrow"], "bow-elevation": ["bow-elevation"], "max-range": ["max-range"],
            "trim": ["trim", "navion"], "linearize": ["linearize", "navion"]}


def _flag_cases():
    for prefix, flags in NUMERIC.items():
        for flag in flags:
            for value, words in (("nan", "is not a finite number"), ("-inf", "is not a finite number"),
                                 ("12abc", "is not a number")):
                yield (f"{prefix[0]} {flag} {value}", [*prefix, flag, value], 2,
                       rf"^aerotraj {prefix[0]}: error: argument {flag}: '{re.escape(value)}' {words}")
    for command, flag in POSITIVE:
        for value in ("0", "-1e6"):               # a negative number is a value, refused by its type
            yield (f"{command} {flag} {value}", [*COMMANDS[command], flag, value], 2,
                   rf"^aerotraj {command}: error: argument {flag}: '{re.escape(value)}' must be greater than zero")


def _file_cases(tmp):
    """Output paths for every command: empty, under a regular file, a file, in /proc."""
    blocker = tmp / "a_file"
    for command, prefix in COMMANDS.items():
        yield (f"{command} --out ''", [*prefix, "--out", ""], 2,
               rf"^aerotraj {command}: error: argument --out: an empty path")
        yield (f"{command} --out under a file", [*prefix, "--out", str(blocker / "sub")], 2,
               rf"^aerotraj {command}: error: --out '.*/a_file/sub': cannot create or write the directory "
               rf"\(Not a directory\); give a writable directory")
    yield ("arrow --out a file", ["arrow", "--out", str(blocker)], 2,
           r"^aerotraj arrow: error: --out '.*a_file': exists and is not a directory")
    yield ("trim --out /proc", ["trim", "navion", "--out", "/proc/aerotraj-test"], 2,
           r"^aerotraj trim: error: --out '/proc/aerotraj-test': cannot create or write the directory")
    yield ("linearize --export ''", ["linearize", "navion", "--export", ""], 2,
           r"argument --export: an empty path; give a directory \(--export \. for the current one\)")
    yield ("linearize --export under a file", ["linearize", "navion", "--export", str(blocker / "x")], 2,
           r"^aerotraj linearize: error: --export '.*a_file/x': cannot create or write the directory")
    yield ("linearize --export /proc", ["linearize", "navion", "--export", "/proc/aerotraj-x"], 2,
           r"--export '/proc/aerotraj-x': cannot create or write the directory")
    yield ("trim missing file", ["trim", str(tmp / "missing.json")], 2, r"no aircraft data file '.*missing\.json'")
    yield "trim broken JSON", ["trim", str(tmp / "broken.json")], 2, r"broken\.json:1:\d+: JSON syntax error"
    yield ("trim non-UTF-8 file", ["trim", str(tmp / "latin.json")], 2,
           r"AIRCRAFT '.*latin\.json': not UTF-8 text \(byte 0: invalid start byte\)")
    yield "trim a directory", ["trim", str(tmp)], 2, r"^aerotraj trim: error: AIRCRAFT '.*'"


#: (id, argv, exit status, regex of the last stderr line, or of stdout for status 0)
CASES = [
    ("no command", [], 2, r"^aerotraj: error: the following arguments are required: COMMAND \(see aerotraj --help\)"),
    ("unknown command", ["nope"], 2, r"^aerotraj: error: argument COMMAND: invalid choice: 'nope'"),
    ("version", ["--version"], 0, rf"^aerotraj {re.escape(__version__)}$"),
    ("help", ["arrow", "--help"], 0, r"--points N"),
    ("unknown option", ["arrow", "--bogus"], 2, r"^aerotraj: error: unrecognized arguments: --bogus"),
    ("missing value", ["arrow", "--V0"], 2, r"^aerotraj arrow: error: argument --V0: expected one argument"),
    ("degenerate launch", ["arrow", "--V0", "1e-9"], 1,
     r"^aerotraj arrow: no answer: simulate: CVODES \(adams\) failed .* at x_f ≈ 0 ft"),
    ("elevation out of range", ["arrow", "--theta0", "95"], 2,
     r"^aerotraj arrow: error: --theta0 95: the elevation must be between -90 and 90 degrees"),
    ("negative elevation is a value", ["arrow", "--theta0", "-1e6"], 2, r"--theta0 -1e\+06: the elevation must be"),
    ("absurd size", ["arrow", "--points", "2000000"], 2,
     r"^aerotraj arrow: error: argument --points: 2000000 points: give 2 to 100000"),
    ("one point", ["arrow", "--points", "1"], 2, r"argument --points: 1 points: give 2 to 100000"),
    ("fractional points", ["arrow", "--points", "1.5"], 2, r"argument --points: '1.5' is not a whole number of points"),
    ("negative points", ["arrow", "--points", "-3"], 2, r"argument --points: -3 points: give 2 to 100000"),
    ("tiny range", ["arrow", "--range", "1e-9", "--points", "2"], 0, r"time of flight \[s\]"),
    ("no aircraft", ["trim"], 2, r"^aerotraj trim: error: the following arguments are required: AIRCRAFT"),
    ("two conditions", ["trim", "navion", "--bank", "30", "--gamma", "2"], 2,
     r"^aerotraj trim: error: give one flight condition, got --bank and --gamma"),
    ("bank beyond 90", ["trim", "navion", "--bank", "95"], 2, r"Turn\.bank = .* \(95°\) is not within ±90°"),
    ("climb at 90", ["trim", "navion", "--gamma", "90"], 2, r"Climb\.gamma = .* \(90°\) is not within ±90°"),
    ("load factor 1", ["trim", "navion", "--load-factor", "1"], 2, r"Turn\.load_factor must exceed 1"),
    ("speeds reversed", ["trim", "navion", "--speeds", "200", "100"], 2, r"--speeds VMIN VMAX needs VMIN < VMAX"),
    ("one speed", ["trim", "navion", "--speeds", "100"], 2, r"argument --speeds: expected 2 arguments"),
    ("negative sweep speed", ["trim", "navion", "--speeds", "-100", "200"], 2,
     r"argument --speeds: '-100' must be greater than zero"),
    ("sweep of a turn", ["trim", "navion", "--speeds", "100", "200", "--bank", "20"], 2,
     r"--speeds sweeps level flight or a climb"),
    ("sweep too long", ["trim", "navion", "--speeds", "100", "200", "--points", "20000"], 2,
     r"argument --points: 20000 speeds: give 2 to 10000"),
    ("far below stall", ["trim", "navion", "--speed", "1e-3"], 1,
     r"^aerotraj trim: no answer: no level flight at V = 0\.001 ft/s, h = 0 ft within the limits: the angle of "
     r"attack reaches its 20° limit \(alpha_max\); minimum trim speed ≈ 80\.74 ft/s$"),
    ("below stall", ["trim", "navion", "--speed", "60"], 1, r"\(alpha_max\); minimum trim speed ≈ 80\.74 ft/s$"),
    # the thrust available (462 lbf, data file) binds before the rudder (±25.64°) in a steady sideslip
    ("sideslip 30", ["trim", "navion", "--beta", "30"], 1,
     r"the thrust reaches its limit T_max = 462 lbf; largest achievable sideslip ≈ 12\.32°; the thrust needed"),
    ("sideslip 45", ["trim", "navion", "--beta", "45"], 1,
     r"the thrust reaches its limit T_max = 462 lbf; largest achievable sideslip ≈ 12\.32°$"),
    ("sideslip -60", ["trim", "navion", "--beta", "-60"], 1,
     r"\(T_max\)|T_max = 462 lbf; largest achievable sideslip ≈ -12\.32°$"),
    ("absurd speed", ["trim", "navion", "--speed", "1e6"], 1,
     r"no trim found for level flight at V = 1e\+06 ft/s.*followed a path of conditions from the reference flight "
     r"only up to V = \d+(\.\d+)? ft/s: there the thrust is [\d.e+]+ times the weight, and beyond it the "
     r"rounding of forces that large exceeds the trim tolerance.*"
     r"try a condition nearer the file's reference flight \(--speed"),
    ("outside the atmosphere", ["trim", "navion", "--altitude", "400000", "--atmosphere"], 1,
     r"the range of the US Standard Atmosphere 1976"),
    ("faster than light", ["trim", "navion", "--speed", "1e300"], 2,
     r"^aerotraj trim: error: --speed 1e\+300: faster than light \(9\.836e\+08 ft/s\)"),
    ("negative altitude is a value", ["trim", "navion", "--altitude", "-1e6"], 0, r"trimmed: level flight at "
                                                                                 r"V = 176 ft/s, h = -1e\+06 ft"),
    ("steep descent", ["trim", "navion", "--gamma", "-89"], 1, r"steepest achievable descent ≈ -6\.996°$"),
    ("absurd turn rate", ["trim", "navion", "--turn-rate", "1e6"], 1,
     r"the thrust reaches its limit T_max = 462 lbf; largest achievable turn rate ≈ 12\.85°/s$"),
    ("absurd load factor", ["trim", "navion", "--load-factor", "1e6"], 1,
     r"coordinated level turn with load factor 1000000\.0, .*the search for the nearest trim within the limits "
     r"\(Ipopt\) failed .*; try a condition nearer the file's reference flight"),
    ("unknown format", ["linearize", "navion", "--format", "c,mat"], 2,
     r"argument --format: unknown format 'mat'; choose from c, casadi, npz, json, matlab"),
    ("no format", ["linearize", "navion", "--format", ""], 2, r"argument --format: give at least one name"),
    ("no outputs", ["linearize", "navion", "--outputs", ","], 2, r"argument --outputs: give at least one name"),
    ("unknown output", ["linearize", "navion", "--outputs", "V,Vel"], 2, r"'Vel' is not a state, control or output"),
    ("nothing to linearize", ["linearize", "navion", "--speed", "40"], 1,
     r"^aerotraj linearize: no answer: no trim to linearize about: .*\(alpha_max\)"),
    ("beyond the maximum range", ["bow-elevation", "--range", "400"], 1,
     r"^aerotraj bow-elevation: no answer: .*beyond the maximum range"),
    ("unknown arc", ["bow-elevation", "--arc", "mid"], 2, r"argument --arc: invalid choice: 'mid'"),
    ("unknown solver", ["bow-elevation", "--solver", "x"], 2, r"argument --solver: invalid choice: 'x'"),
    ("target too high", ["bow-elevation", "--target-height", "1e6"], 1, r"no answer: .*out of reach"),
    ("tailwind overtakes the arrow", ["bow-elevation", "--wind", "-1e6"], 2,
     r"^aerotraj bow-elevation: error: --wind -1e\+06: a tailwind at least as fast as the launch speed \(210 ft/s\) "
     r"overtakes the arrow"),
    ("max-range tailwind", ["max-range", "--wind", "-300", "--speed", "250"], 2,
     r"^aerotraj max-range: error: --wind -300: a tailwind at least as fast as the launch speed \(250 ft/s\)"),
    ("max-range target too high", ["max-range", "--target-height", "1e6"], 1, r"no answer: .*out of reach"),
]


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("inputs")
    (tmp / "a_file").write_text("a regular file")
    (tmp / "broken.json").write_text('{"name": broken')
    (tmp / "latin.json").write_bytes(b"\xff\xfe{}")
    return tmp


def run(argv):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = cli.main(argv)
    return code, out.getvalue(), err.getvalue()


def check(argv, code, pattern):
    got, out, err = run(argv)
    assert "Traceback" not in err + out
    assert got == code, (got, err)
    if code == 0:
        assert re.search(pattern, out, re.MULTILINE), out[-500:]
        return
    lines = err.strip().splitlines()
    assert lines and re.search(pattern, lines[-1]), err
    if code == 2:
        assert len(lines) == 1, err                       # bad input: one line, nothing else
    if argv[:1] in (["trim"], ["linearize"]):
        assert "guess=" not in err + out and "limits=" not in err + out     # only console options


@pytest.mark.parametrize("argv, code, pattern", [c[1:] for c in CASES] + [c[1:] for c in _flag_cases()],
                         ids=[c[0] for c in CASES] + [c[0] for c in _flag_cases()])
def test_bad_input(argv, code, pattern):
    check(argv, code, pattern)


FILE_IDS = [c[0] for c in _file_cases(__import__("pathlib").Path("/x"))]


@pytest.mark.parametrize("index", range(len(FILE_IDS)), ids=FILE_IDS)
def test_bad_path(files, index):
    _, argv, code, pattern = list(_file_cases(files))[index]
    check(argv, code, pattern)


def test_the_table_is_at_least_ninety_cases():
    assert len(CASES) + len(list(_flag_cases())) + len(FILE_IDS) >= 90


# ------------------------------------------------------------------------------------------
# Property tests: random values for every numeric option
# ------------------------------------------------------------------------------------------

def values():
    """Numbers of any size and sign as the console would see them, and arbitrary text."""
    numbers = st.floats(allow_nan=True, allow_infinity=True).map(repr)
    integers = st.integers(min_value=-10**30, max_value=10**30).map(str)
    words = st.text(alphabet=st.characters(blacklist_categories=("Cs",), blacklist_characters="\0"), max_size=12)
    return st.one_of(numbers, integers, words, st.sampled_from(["-", "--", "-e5", "1e", "0x10", "١٢", " 5 ", "+inf"]))


def _parser_of(prefix):
    return cli.build_parser([prefix[0]])


def _dest(prefix, flag):
    return "range_yd" if (prefix[0], flag) == ("arrow", "--range") else flag.lstrip("-").replace("-", "_")


PARSE_CASES = [(prefix, flag) for prefix, flags in NUMERIC.items() for flag in flags]


@pytest.mark.parametrize("prefix, flag", PARSE_CASES, ids=[f"{p[0]} {f}" for p, f in PARSE_CASES])
@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(text=values())
def test_numeric_options_parse_to_a_finite_number_or_one_line_error(prefix, flag, text):
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        try:
            args = _parser_of(prefix).parse_args([*prefix, f"{flag}={text}"])
        except SystemExit as stop:
            assert stop.code == 2
            lines = err.getvalue().strip().splitlines()
            assert len(lines) == 1 and f"argument {flag}:" in lines[0], err.getvalue()
            return
    value = getattr(args, _dest(prefix, flag))
    assert isinstance(value, float) and math.isfinite(value)
    assert value == float(text)
    # the same value as a separate argument parses the same (negative numbers are values)
    with contextlib.redirect_stderr(io.StringIO()):
        try:
            again = _parser_of(prefix).parse_args([*prefix, flag, text])
        except SystemExit:
            assert text.startswith("-") and not re.fullmatch(r"-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?", text)
            return
    assert getattr(again, _dest(prefix, flag)) == value


TRIM_FLAGS = NUMERIC[("trim", "navion")]


@pytest.mark.parametrize("flag", TRIM_FLAGS)
@settings(max_examples=8, deadline=None)
@given(number=st.one_of(st.floats(allow_nan=False, allow_infinity=False, width=32),
                        st.sampled_from([1e-300, -1e-300, 1e300, -1e300, 89.999, -89.999, 1.0, 0.0])))
def test_trim_never_tracebacks_for_any_number(flag, number):
    code, out, err = run(["trim", "navion", flag, repr(number), "--json"])
    assert code in (0, 1, 2), err
    assert "Traceback" not in err and "internal error" not in err
    if code:
        assert err.strip().splitlines()[-1].startswith("aerotraj trim: ")


@settings(max_examples=10, deadline=None)
@given(V0=st.floats(50.0, 1e3), theta0=st.floats(-30.0, 30.0), range_yd=st.floats(1e-3, 150.0))
def test_arrow_never_tracebacks_for_plausible_numbers(V0, theta0, range_yd):
    """Regular flights only: a flight that turns back (x_f not monotonic) takes CVODES
    seconds to give up on, and those are rows of the table instead."""
    code, out, err = run(["arrow", "--V0", repr(V0), "--theta0", repr(theta0), "--range", repr(range_yd),
                          "--points", "2", "--json"])
    assert code in (0, 1, 2), err
    assert "Traceback" not in err and "internal error" not in err
