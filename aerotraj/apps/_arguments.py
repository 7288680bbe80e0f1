"""The console's options: a parser where negative numbers are values, checked numbers and sizes,
``--out``/``--json``/``--quiet``, ``--workers``/``--scheduler``, and the ``main`` of an app.

The contract is described in :mod:`aerotraj.apps._common`.
"""

from __future__ import annotations

import argparse
import math
import os
import re
from pathlib import Path
from typing import Callable, Sequence

from ._exits import EPILOG, EXIT, UsageError, guarded

__all__ = ["Parser", "make_main", "add_out_argument", "add_output_arguments", "add_cluster_arguments", "check_cluster",
           "usable_cores", "finite_float", "positive_float", "count", "MAX_WORKERS"]

#: Most local Dask workers ``--workers`` starts.
MAX_WORKERS = 256


#: Negative numbers in any float notation (-1e6, -.5, -inf) are values, not options.
_NEGATIVE_NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^-(inf|infinity|nan)$", re.IGNORECASE)


class Parser(argparse.ArgumentParser):
    """An :class:`argparse.ArgumentParser` for the console: negative numbers are values, errors one line.

    Parameters
    ----------
    *args, **kwargs
        As for :class:`argparse.ArgumentParser`.
    """

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = _NEGATIVE_NUMBER        # argparse's own hook for "-5" / "-.5"

    def _get_values(self, action, arg_strings):
        # argparse drops a "--" given as an option's value (--V0=--) and stores [] untyped
        if action.option_strings and action.nargs is None and arg_strings == ["--"]:
            self.error(f"argument {'/'.join(action.option_strings)}: expected one argument, got '--'")
        return super()._get_values(action, arg_strings)

    def error(self, message: str):
        """Print ``prog: error: message`` and the help hint on one line; exit status 2.

        Parameters
        ----------
        message : str
            argparse's message (it names the argument).
        """
        self.exit(EXIT["bad_input"], f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def make_main(add_arguments: Callable[[argparse.ArgumentParser], None],
              run: Callable[[argparse.Namespace], int], *, prog: str, description: str | None = None,
              ) -> Callable[[Sequence[str] | None], int]:
    """The ``main(argv=None) -> int`` of a ``problems/`` script for one app.

    Parameters
    ----------
    add_arguments, run : callable
        The app's ``add_arguments(parser)`` and ``run(args) -> int``.
    prog : str
        Program name shown in usage and error messages.
    description : str, optional
        Parser description (the first line of the app's docstring, typically).

    Returns
    -------
    callable
        ``main(argv=None)``: parses ``argv`` (default ``sys.argv[1:]``) with the same
        options as the ``aerotraj`` subcommand and returns the exit status, guarded as
        :func:`guarded` describes.
    """

    def main(argv: Sequence[str] | None = None) -> int:
        """Run the app as its ``problems/`` script would: parse `argv`, return the exit status.

        Parameters
        ----------
        argv : sequence of str, optional
            Command-line arguments (default ``sys.argv[1:]``).
        """
        def work():
            parser = Parser(prog=prog, description=description, epilog=EPILOG)
            add_arguments(parser)
            args = parser.parse_args(None if argv is None else list(argv))
            return run(args)

        return guarded(prog, work)

    return main


def _out_path(option: str) -> Callable[[str], Path]:
    def parse(text: str) -> Path:
        if text.strip() == "":
            raise argparse.ArgumentTypeError(f"an empty path; give a directory ({option} . for the current one)")
        if "\0" in text:
            raise argparse.ArgumentTypeError(f"{text!r} contains a NUL byte; give a directory path")
        return Path(text)

    return parse


def add_out_argument(parser: argparse.ArgumentParser, what: str, *, option: str = "--out",
                     help: str | None = None) -> None:
    """Add ``--out DIR``: where the app writes ``result.json`` and ``what`` (an empty path is refused).

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The app's parser.
    what : str
        The files besides result.json, for the help.
    option : str
        The option's name (another output directory, e.g. ``--export``).
    help : str, optional
        Its help instead of the ``--out`` one.
    """
    parser.add_argument(option, metavar="DIR", type=_out_path(option), default=None,
                        help=help or f"directory for result.json and {what} (created if missing; checked before the "
                             f"work starts). result.json lists the files of the run; a run with no answer "
                             f"replaces them by a result.json with success false, an interrupted or "
                             f"failed run leaves them as they were. Without it nothing is written")


def add_output_arguments(parser: argparse.ArgumentParser, what: str) -> None:
    """Add ``--out DIR`` (:func:`add_out_argument`), ``--json`` and ``--quiet``.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The app's parser.
    what : str
        The files ``--out`` writes besides result.json.
    """
    add_out_argument(parser, what)
    parser.add_argument("--json", action="store_true",
                        help="print the result as JSON: exactly what result.json holds (with --out)")
    parser.add_argument("--quiet", action="store_true",
                        help="no progress bar and no 'wrote ...' line (the answer and errors are still printed)")


def add_cluster_arguments(parser: argparse.ArgumentParser, what: str) -> None:
    """Add ``--workers N`` or (exclusive) ``--scheduler ADDRESS``: where Dask runs the work.

    Check them with :func:`check_cluster` before the work starts.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The app's parser.
    what : str
        The pieces of work that run on the workers (``"the altitudes"``).
    """
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--workers", type=count(1, MAX_WORKERS, "workers"), default=None, metavar="N",
                       help=f"run {what} on a Dask LocalCluster of N worker processes (1 to {MAX_WORKERS})")
    where.add_argument("--scheduler", default=None, metavar="ADDRESS",
                       help=f"run {what} on an existing Dask cluster (tcp://HOST:PORT)")
    parser.add_argument("--force-workers", action="store_true",
                        help="allow --workers above the number of cores of this machine")


def usable_cores() -> int:
    """The cores this process may run on (its CPU affinity where the system tells it)."""
    if hasattr(os, "sched_getaffinity"):
        return max(1, len(os.sched_getaffinity(0)))
    return max(1, os.cpu_count() or 1)


def check_cluster(args: argparse.Namespace) -> None:
    """Refuse ``--workers``/``--scheduler`` when Dask distributed is missing: before the work, exit 2.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options of an app with :func:`add_cluster_arguments`.

    Raises
    ------
    UsageError
        Dask distributed is not installed (the message gives the install command), or
        ``--workers`` asks for more worker processes than the machine has cores (each one
        a process of about 80 MB competing for them) without ``--force-workers``.
    """
    if args.workers is None and args.scheduler is None:
        return
    cores = usable_cores()
    if args.workers is not None and args.workers > cores and not getattr(args, "force_workers", False):
        raise UsageError(f"argument --workers: {args.workers} workers on a machine with {cores} "
                         f"core{'s' if cores > 1 else ''}; give at most {cores}, or add --force-workers to start "
                         f"more")
    import importlib.util

    if importlib.util.find_spec("distributed") is None:
        what = f"--workers {args.workers}" if args.workers is not None else f"--scheduler {args.scheduler}"
        raise UsageError(f"{what} needs Dask distributed: pip install 'aerotraj[distributed]' (or run without "
                         f"it, in this process)")


def finite_float(text: str) -> float:
    """argparse type: a finite number (``nan`` and ``inf`` are refused).

    Parameters
    ----------
    text : str
        The option's value.

    Returns
    -------
    float
        The number.
    """
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"{text!r} is not a finite number; give a finite value")
    return value


def positive_float(text: str) -> float:
    """argparse type: a finite number greater than zero.

    Parameters
    ----------
    text : str
        The option's value.

    Returns
    -------
    float
        The number.
    """
    value = finite_float(text)
    if not value > 0:
        raise argparse.ArgumentTypeError(f"{text!r} must be greater than zero")
    return value


def count(minimum: int, maximum: int, what: str = "points") -> Callable[[str], int]:
    """argparse type factory: an integer in ``[minimum, maximum]`` (the documented cap of a size).

    Parameters
    ----------
    minimum, maximum : int
        The accepted range.
    what : str
        What is counted, for the message.

    Returns
    -------
    callable
        The type function.
    """

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a whole number of {what}") from None
        if not minimum <= value <= maximum:
            raise argparse.ArgumentTypeError(f"{value} {what}: give {minimum} to {maximum} (the cap bounds "
                                             f"the time and memory of a run)")
        return value

    parse.__name__ = f"count of {what}"
    return parse
