"""How a console run ends: exit statuses, the one-line error report, the guard around a run.

:data:`EXIT` lists the statuses; :func:`guarded` turns every way a run can end (an answer,
bad input, an interrupt, a closed pipe, a bug) into one and never a traceback;
:func:`reports_errors` maps an app's exceptions to "bad input" (2) or "no answer" (1)
with one line naming the cause. The contract is described in :mod:`aerotraj.apps._common`.
"""

from __future__ import annotations

import argparse
import functools
import os
import sys
from typing import Callable

from ._output import Interrupts, OutputPathError, discard_open

__all__ = ["EXIT", "EPILOG", "DEBUG_VARIABLE", "UsageError", "guarded", "reports_errors"]

#: The exit statuses of every command.
EXIT = {"answer": 0, "no_answer": 1, "bad_input": 2, "internal": 3, "interrupted": 130, "broken_pipe": 141}


#: The end of every --help: exit statuses and the failed-run policy of --out.
EPILOG = ("exit status: 0 an answer, 1 no answer, 2 bad input, 3 internal error (AEROTRAJ_DEBUG=1 shows the "
          "traceback), 130 interrupted, 141 output pipe closed. --out DIR: result.json lists the run's files; a "
          "run with no answer replaces them by a result.json with success false; an interrupted or failed run "
          "leaves the earlier files as they were.")


#: Set to 1 to see the traceback of an unexpected error instead of its one-line summary.
DEBUG_VARIABLE = "AEROTRAJ_DEBUG"


class UsageError(ValueError):
    """Bad console input found after parsing (exit status 2); the message names the option and the fix."""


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
