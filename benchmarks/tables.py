"""Benchmark: tabulated data (:class:`aerotraj.tables.Table`).

Run ``python benchmarks/tables.py [--repeats N] [--points N] [--section NAME ...]``
(``--help`` for the options; progress on stderr). Every figure is a median over
repeats, measured interleaved with its baselines in this run, and printed as a ratio (no
absolute timing is asserted anywhere).

Sections (``SECTIONS``; each a function of the parsed options returning table rows):

``evaluation``
    The cost of one evaluation of a table's value, gradient and Hessian, for
    ``Table`` with each method against ``casadi.interpolant`` with ``"linear"`` and
    ``"bspline"``, over 1-D (20 breakpoints), 2-D (20 x 10) and 3-D (10 x 10 x 10)
    grids of random data. Each variant is written the same way: an ``SX`` expression of
    the arguments (the interpolants enter it as calls), its gradient or Hessian by
    CasADi's AD, one ``casadi.Function`` mapped over ``--points`` random points and
    called once with them; the figure is the time per point. Target: ``Table`` no slower
    than ``casadi.interpolant("linear")`` for the value and the gradient (ratio <= 1).
    The linear interpolant's Hessian is zero almost everywhere, so its Hessian figure is
    a floor, not a like-for-like cost.

A further section is added by registering a function in ``SECTIONS``.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import casadi as ca
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from trim_linearize import median_times, progress  # noqa: E402

from aerotraj.tables import METHODS, Table  # noqa: E402

GRIDS = {"1-D": (20,), "2-D": (20, 10), "3-D": (10, 10, 10)}
BASELINES = ("linear", "bspline")
DERIVATIVES = ("value", "gradient", "Hessian")


def expression(variant: tuple[str, str], grid, values, x: ca.SX) -> ca.SX:
    """The table's value at the symbols ``x``: ``("interpolant", kind)`` or ``("Table", method)``."""
    source, kind = variant
    if source == "interpolant":
        # casadi.interpolant wants the values in Fortran order (first axis fastest)
        return ca.interpolant(kind, kind, [list(a) for a in grid], values.ravel(order="F"))(x)
    return Table("bench", grid, values, method=kind)(*ca.vertsplit(x))


VARIANTS = tuple(("interpolant", kind) for kind in BASELINES) + tuple(("Table", m) for m in METHODS)
REFERENCE = ("interpolant", "linear")


def evaluation_rows(options) -> list[tuple]:
    """Rows ``(grid, what, variant, ns per point, ratio to the linear interpolant, target)``."""
    rng = np.random.default_rng(0)
    rows = []
    for label, shape in GRIDS.items():
        grid = [np.sort(rng.uniform(0.0, 1.0, n)) for n in shape]
        for axis in grid:
            axis[0], axis[-1] = 0.0, 1.0
        values = rng.normal(size=shape)
        points = ca.DM(rng.uniform(0.0, 1.0, (len(shape), options.points)))
        x = ca.SX.sym("x", len(shape))
        for what in DERIVATIVES:
            progress(f"{label} {what}")
            calls = []
            for variant in VARIANTS:
                f = expression(variant, grid, values, x)
                out = {"value": f, "gradient": ca.gradient(f, x), "Hessian": ca.hessian(f, x)[0]}[what]
                mapped = ca.Function(f"{variant[1]}_{what}", [x], [out]).map(options.points)
                calls.append(lambda mapped=mapped, points=points: mapped(points))
            times = dict(zip(VARIANTS, median_times(calls, options.repeats)))
            for variant in VARIANTS:
                target = "<= 1" if variant[0] == "Table" and what != "Hessian" else ""
                rows.append((label, what, " ".join(variant), times[variant] / options.points * 1e9,
                             times[variant] / times[REFERENCE], target))
    return rows


def print_evaluation(rows) -> None:
    """The evaluation rows as one table."""
    print(f"{'grid':5} {'what':9} {'variant':22} {'ns/point':>10} {'/ linear':>9} {'target':>7}")
    for label, what, name, ns, ratio, target in rows:
        met = ("met" if ratio <= 1.0 else "missed") if target else ""
        print(f"{label:5} {what:9} {name:22} {ns:10.0f} {ratio:9.2f} {target:>7} {met}")


SECTIONS = {"evaluation": (evaluation_rows, print_evaluation)}


def main(argv=None) -> int:
    """Run the chosen sections and print their tables."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=15, help="timing rounds (median; default 15)")
    parser.add_argument("--points", type=int, default=2000, help="points per evaluation call (default 2000)")
    parser.add_argument("--section", nargs="+", choices=tuple(SECTIONS), default=tuple(SECTIONS),
                        help="sections to run (default all)")
    options = parser.parse_args(argv)
    for name in options.section:
        rows_of, show = SECTIONS[name]
        print(f"\n== {name}")
        show(rows_of(options))
    return 0


if __name__ == "__main__":
    sys.exit(main())
