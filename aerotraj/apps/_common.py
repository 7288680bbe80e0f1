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

Where the pieces live: options in :mod:`._arguments`, exits in :mod:`._exits`, the end
of a run in :mod:`._publish`, the files of a run in :mod:`._output`; this module gathers
them, so an app imports what it needs from one place. :func:`add_out_argument` adds
``--out`` alone (an ``--export`` directory).
"""

from __future__ import annotations

from ._arguments import MAX_WORKERS, Parser, add_cluster_arguments, add_out_argument, add_output_arguments, \
    check_cluster, count, finite_float, make_main, positive_float, usable_cores
from ._exits import DEBUG_VARIABLE, EPILOG, EXIT, UsageError, guarded, reports_errors
from ._output import RunOutput, open_output
from ._progress import progress_bar
from ._publish import format_table, publish

__all__ = ["Parser", "make_main", "guarded", "add_out_argument", "add_output_arguments", "format_table",
           "reports_errors", "positive_float", "finite_float", "count", "publish", "open_output", "RunOutput",
           "progress_bar", "UsageError", "EXIT", "add_cluster_arguments", "check_cluster", "MAX_WORKERS",
           "usable_cores", "EPILOG", "DEBUG_VARIABLE"]
