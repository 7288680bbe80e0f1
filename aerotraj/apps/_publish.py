"""The end of a successful or answerless run: commit its files, print the answer or its JSON.

The contract is described in :mod:`aerotraj.apps._common`.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Iterable, Mapping, Sequence

from ._exits import EXIT
from ._output import PRODUCER, RunOutput, check_finite

__all__ = ["publish", "format_table"]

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
