"""What the command-line apps share: parsing, ``--out``/``--json``/``--quiet``, exit codes, progress.

Every app module in :mod:`aerotraj.apps` exposes ``add_arguments(parser)`` and
``run(args) -> int``; the console command (:mod:`aerotraj.cli`) and the scripts in
``problems/`` (:func:`make_main`) both call them. The contract an app follows:

``add_arguments(parser)``
    Numbers with :func:`finite_float`, :func:`positive_float` or :func:`count` (a
    bounded integer: every size has a documented cap); ``add_output_arguments(parser,
    what)`` adds ``--out DIR``, ``--json`` and ``--quiet``. The parser is a
    :class:`Parser`: negative numbers are values everywhere (``--wind -1e6``) and a bad
    option ends with ONE line naming it, exit status 2.

``run(args)``, decorated with ``@reports_errors(PROG)``
    1. ``out = open_output(args.out)`` FIRST, before any work: the directory is created
       and proven writable, or the run stops at once (exit 2). ``None`` without ``--out``.
    2. ``progress = progress_bar("what", quiet=args.quiet)`` and hand it to long work
       (``trim_sweep(..., progress=progress)``, ``map_chunks(..., progress=progress)``,
       or call ``progress(done, total)``): a bar on stderr only on a terminal, and the
       point where a Ctrl-C that a solver swallowed stops the work (so hand it over even
       when nothing is drawn).
    3. Write each file into ``with out.path("name.png") as tmp: savefig(tmp)`` (a
       directory writer such as an export writes into ``out.staging``).
    4. ``return publish(args, record, text, out, success=..., message=...)``: commits
       the files and ``result.json`` (which lists them under ``"files"``, with their
       ``"sha256"``) as one set,
       prints ``text`` or, with ``--json``, exactly the JSON written to result.json,
       says what it wrote and returns the exit status.

Exit statuses (:data:`EXIT`): 0 an answer; 1 no answer (the problem has no solution
within the limits, or the solver failed: the line says which and what to try); 2 bad
input (an option, a data file, an unusable ``--out``); 3 an unexpected internal error
(one line; ``AEROTRAJ_DEBUG=1`` shows the traceback); 130 interrupted (Ctrl-C); 141
the reader of the output went away (``| head``). No traceback reaches the console.

Failed runs and ``--out`` (the policy, also in the README): a run that ends with NO
ANSWER replaces the directory's set as a whole: its ``result.json`` says ``"success":
false`` (with the reason and the best figure) and the previous run's files it lists are
removed, so the directory never describes an older answer as if it were current. A run
that stops for any other reason (bad input, an error, Ctrl-C, SIGKILL) changes nothing:
the previous files stay as they were. See :mod:`aerotraj.apps._output`.

Older helpers kept for apps not yet moved to the contract: :func:`add_out_argument`
(``--out`` alone), :func:`output_directory` (checks and creates the directory) and
:func:`write_result` (one atomic result.json, without the file list).
"""

from __future__ import annotations

import argparse
import functools
import json
import math
import os
import re
import sys
from pathlib import Path
from typing import Callable, Iterable, Mapping, Sequence

from ..files import write_text
from ._output import MANIFEST, PRODUCER, Interrupts, OutputPathError, RunOutput, check_finite, discard_open, open_output
from ._progress import progress_bar

__all__ = ["Parser", "make_main", "guarded", "add_out_argument", "add_output_arguments", "output_directory",
           "write_result", "format_table", "reports_errors", "positive_float", "finite_float", "count",
           "publish", "open_output", "RunOutput", "progress_bar", "UsageError", "EXIT", "add_cluster_arguments",
           "check_cluster", "MAX_WORKERS", "usable_cores"]

#: Most local Dask workers ``--workers`` starts.
MAX_WORKERS = 256
#: The exit statuses of every command.
EXIT = {"answer": 0, "no_answer": 1, "bad_input": 2, "internal": 3, "interrupted": 130, "broken_pipe": 141}
#: The end of every --help: exit statuses and the failed-run policy of --out.
EPILOG = ("exit status: 0 an answer, 1 no answer, 2 bad input, 3 internal error (AEROTRAJ_DEBUG=1 shows the "
          "traceback), 130 interrupted, 141 output pipe closed. --out DIR: result.json lists the run's files; a "
          "run with no answer replaces them by a result.json with success false; an interrupted or failed run "
          "leaves the earlier files as they were.")
#: Set to 1 to see the traceback of an unexpected error instead of its one-line summary.
DEBUG_VARIABLE = "AEROTRAJ_DEBUG"

#: Negative numbers in any float notation (-1e6, -.5, -inf) are values, not options.
_NEGATIVE_NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^-(inf|infinity|nan)$", re.IGNORECASE)


class UsageError(ValueError):
    """Bad console input found after parsing (exit status 2); the message names the option and the fix."""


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


def _debug() -> bool:
    return os.environ.get(DEBUG_VARIABLE, "") not in ("", "0")


def _silence_stdout() -> None:
    """After a closed pipe: point stdout at /dev/null so the interpreter's final flush is quiet."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):   # no file descriptor (a StringIO): nothing to point
        return                                      # elsewhere, and the reader has gone anyway


def guarded(prog: str, work: Callable[[], int]) -> int:
    """Run ``work()`` and turn every way it can end into an exit status, never a traceback.

    Parameters
    ----------
    prog : str
        Program name for the messages.
    work : callable
        Parses and runs; returns the exit status.

    Returns
    -------
    int
        ``work()``'s status; argparse's exit status; 130 on Ctrl-C; 141 if stdout was
        closed by its reader; 3 (one line, ``AEROTRAJ_DEBUG=1`` for the traceback) for
        any other exception.
    """
    def interrupted():
        done = ("the files of this run were written in full first" if Interrupts.commits
                else "files of earlier runs are unchanged")
        print(f"\n{prog}: interrupted (Ctrl-C); {done}", file=sys.stderr)
        return EXIT["interrupted"]

    try:
        with Interrupts.watch():
            status = int(work() or 0)
            sys.stdout.flush()              # a closed pipe shows here, inside the guard
            if Interrupts.seen:             # swallowed by a solver: still an interrupt
                return interrupted()
        return status
    except SystemExit as stop:              # argparse: --help (0) or a bad option (2)
        return stop.code if isinstance(stop.code, int) else (0 if stop.code is None else EXIT["bad_input"])
    except KeyboardInterrupt:
        return interrupted()
    except BrokenPipeError:
        _silence_stdout()
        return EXIT["broken_pipe"]
    except Exception as err:                # a bug: one line, unless debugging
        if _debug():
            raise
        print(f"{prog}: internal error: {type(err).__name__}: {err} (this is a bug in aerotraj; run with "
              f"{DEBUG_VARIABLE}=1 for the traceback)", file=sys.stderr)
        return EXIT["internal"]
    finally:
        discard_open()                      # a run that stopped early leaves no staging directory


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


def output_directory(path: Path | str, option: str = "--out") -> Path:
    """Create the ``option`` directory (and its parents) and return it; for single-file writers.

    Prefer :func:`open_output`, which also stages the files and commits them as one set.

    Parameters
    ----------
    path : str or Path
        The directory.
    option : str
        The option that gave it, for messages.

    Returns
    -------
    Path
        The directory, existing.

    Raises
    ------
    OutputPathError
        The path is empty, is a file, or cannot be created or written.
    """
    RunOutput(path, option=option, manifest=False).discard()
    return Path(path)


def write_result(directory: Path | str, result: Mapping, name: str = MANIFEST) -> Path:
    """Write ``result`` as strict JSON (indented, keys in the given order) atomically; return the path.

    Prefer :func:`publish`, which also lists the run's files.

    Parameters
    ----------
    directory : str or Path
        An existing directory.
    result : mapping
        The record.
    name : str
        File name (default result.json).

    Returns
    -------
    Path
        The file written.

    Raises
    ------
    ValueError
        If a number in ``result`` is NaN or infinite (the message names its key): a result
        file never carries a non-number silently.
    """
    check_finite(result)
    return write_text(Path(directory) / name, json.dumps(result, indent=2, allow_nan=False) + "\n")


def publish(args: argparse.Namespace, record: Mapping, text: str | None, out: RunOutput | None = None, *,
            success: bool = True, message: str | None = None, prog: str | None = None,
            extra: Sequence[RunOutput | None] = ()) -> int:
    """End a run: commit its files, print the answer, say what was written, return the exit status.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options (``json`` and ``quiet`` are read if present).
    record : mapping
        The result; with ``out`` it becomes result.json with ``"files"`` appended.
    text : str or None
        The human-readable answer, printed without ``--json`` (None: nothing).
    out : RunOutput, optional
        The ``--out`` directory (:func:`open_output`); None writes nothing.
    success : bool
        False if the run has no answer: status 1 and ``prog: no answer: message`` on
        stderr; the files are still committed (a result.json with success false
        replaces the earlier set).
    message : str, optional
        The reason for no answer.
    prog : str, optional
        Program name for that line.
    extra : sequence of RunOutput
        Other directories to commit without a manifest (``--export``).

    Returns
    -------
    int
        0, or 1 when ``success`` is False.
    """
    as_json, quiet = getattr(args, "json", False), getattr(args, "quiet", False)
    written_paths = []
    for other in extra:
        if other is not None:
            other.commit()
            written_paths += other.committed
    if out is not None:
        written = out.commit(record)
        written_paths += out.committed
    else:
        written = {**record, "producer": PRODUCER, "files": [], "sha256": {}}
        check_finite(written)
    if as_json:
        print(json.dumps(written, indent=2, allow_nan=False))
    elif text is not None:
        print(text)
    if not success:
        print(f"{prog or 'aerotraj'}: no answer: {message}", file=sys.stderr)
    if written_paths and not quiet:
        print("wrote " + ", ".join(str(p) for p in written_paths), file=sys.stderr if as_json else sys.stdout)
    return EXIT["answer"] if success else EXIT["no_answer"]


def format_table(headers: Sequence[str], rows: Iterable[Sequence[object]]) -> str:
    """Rows as a plain-text table: the first column left-aligned, the others right-aligned.

    Parameters
    ----------
    headers : sequence of str
        Column titles.
    rows : iterable of sequences
        Cells, printed with ``str``; format numbers before passing them in.

    Returns
    -------
    str
        The table, a rule under the headers.
    """
    rows = [[str(c) for c in row] for row in rows]
    table = [list(headers)] + rows
    widths = [max(len(r[j]) for r in table) for j in range(len(headers))]

    def line(cells):
        return "  ".join(c.ljust(w) if j == 0 else c.rjust(w) for j, (c, w) in enumerate(zip(cells, widths)))

    return "\n".join([line(table[0]), "  ".join("-" * w for w in widths)] + [line(r) for r in rows])


def reports_errors(prog: str) -> Callable[[Callable[[argparse.Namespace], int]], Callable[..., int]]:
    """Decorator for ``run(args)``: an expected failure prints one line and returns its exit status.

    ``ValueError`` (bad input: :class:`UsageError`, :class:`~aerotraj.model.ModelInputError`,
    data-file errors) and ``OSError`` (an unusable path, a missing file) give status 2;
    ``ArithmeticError`` (:class:`~aerotraj.model.SingularityError`) and ``RuntimeError``
    (solver failures) give 1 ("no answer"). The line is ``"<prog>: error: <message>"`` on
    stderr. Anything else propagates to :func:`guarded`.

    Parameters
    ----------
    prog : str
        Program name for the messages.

    Returns
    -------
    callable
        The decorator.
    """

    def decorate(run):
        @functools.wraps(run)
        def wrapped(args):
            try:
                return _interruptible(run, args)
            except (ValueError, OSError) as err:
                if isinstance(err, BrokenPipeError):
                    raise
                print(f"{prog}: error: {_one_line(err)}", file=sys.stderr)
                return EXIT["bad_input"]
            except (ArithmeticError, RuntimeError) as err:
                if isinstance(err, RecursionError):
                    raise
                print(f"{prog}: no answer: {_one_line(err)}", file=sys.stderr)
                return EXIT["no_answer"]
            finally:
                discard_open()              # outputs not committed: the earlier files stay

        return wrapped

    return decorate


def _interruptible(run, args):
    try:
        return run(args)
    except Exception:
        if Interrupts.seen:                 # a solver turned Ctrl-C into its own error
            raise KeyboardInterrupt from None
        raise


def _one_line(err: BaseException) -> str:
    text = str(err) if not isinstance(err, OSError) or isinstance(err, OutputPathError) or not err.filename \
        else f"{err.filename}: {err.strerror}"
    return " ".join(text.split()) or type(err).__name__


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
