"""One run's files in one ``--out`` directory: checked first, staged, committed as a set.

:func:`open_output` checks the directory BEFORE the work starts (it creates it and a
private staging directory inside it, ``.aerotraj-run-PID-XXXX``, so an impossible or
unwritable path fails in a second, not after a long solve). The run writes each file
into the staging directory (:meth:`RunOutput.path`, through
:func:`aerotraj.files.atomic_path`), and :meth:`RunOutput.commit` then, holding an
exclusive lock on the directory (``flock``, so concurrent runs commit one after the
other) and with Ctrl-C deferred:

1. renames every staged file onto its name in the directory (``os.replace``: each file
   is the old one or the complete new one, never half);
2. writes ``result.json`` last, atomically, listing the files of the run under
   ``"files"`` and their SHA-256 under ``"sha256"`` (a reader can check that the files
   beside it are the ones it describes: only a SIGKILL between the renames of step 1
   and step 2 can leave newer files beside an older result.json, and the hashes show it);
3. removes the files the previous ``result.json`` listed that this run did not write,
   so the directory never holds two runs' files without saying so — but only files that
   are provably a previous run's own: the previous result.json carries the marker
   ``"producer": "aerotraj VERSION"`` (:data:`PRODUCER`; a result.json without it is
   another program's and is never trusted), the name is a plain file name, and the file
   is a regular file whose SHA-256 is still the one recorded (a file the user edited,
   replaced or symlinked stays).

A run that stops before :meth:`~RunOutput.commit` (bad input, an exception, Ctrl-C,
SIGKILL) leaves the directory's earlier files untouched; its staging directory is
removed on the way out, or by the next run if the process was killed.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import re
import shutil
import signal
import tempfile
import threading
from pathlib import Path
from typing import Mapping

from .. import __version__
from ..files import FileWriteError, atomic_path, sha256_of, write_text

__all__ = ["RunOutput", "open_output", "check_finite", "discard_open", "MANIFEST", "PRODUCER", "Interrupts"]

#: The result file of a run, written last; its ``"files"`` lists what the run wrote.
MANIFEST = "result.json"
#: The ``"producer"`` of every result.json this program writes: how a later run recognises
#: a previous run of aerotraj (a result.json without it is another program's, never trusted).
PRODUCER = f"aerotraj {__version__}"
_PRODUCER_PREFIX = "aerotraj "
_STAGING = re.compile(r"^\.aerotraj-run-(\d+)-")

try:                                    # POSIX; elsewhere commits are not serialised
    import fcntl
except ImportError:                     # pragma: no cover - Windows
    fcntl = None  # type: ignore[assignment]


class OutputPathError(FileWriteError, ValueError):
    """An ``--out``/``--export`` path that cannot be used (bad input, exit status 2).

    Parameters
    ----------
    option : str
        The option that gave the path (``--out``).
    path : str or Path
        The path.
    reason : str
        What is wrong and what to do.
    """

    def __init__(self, option: str, path, reason: str):
        OSError.__init__(self, f"{option} {os.fspath(path)!r}: {reason}")
        self.path, self.option = Path(path), option


def check_finite(record: Mapping, where: str = "") -> None:
    """Raise ValueError naming the key of the first NaN or infinite number in ``record``.

    Parameters
    ----------
    record : mapping
        A result record (nested mappings, lists and scalars).
    where : str
        Key path of ``record`` itself in the message (for the recursion).
    """
    def check(obj, at):
        if isinstance(obj, float) and not math.isfinite(obj):
            raise ValueError(f"result value {at} is {obj}; refusing to write a non-finite result")
        if isinstance(obj, Mapping):
            for k, v in obj.items():
                check(v, f"{at}[{k!r}]" if at else repr(k))
        elif isinstance(obj, (list, tuple)):
            for i, v in enumerate(obj):
                check(v, f"{at}[{i}]")

    check(record, where)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _remove_dead_staging(directory: Path) -> None:
    """Staging directories left by killed runs (their process is gone)."""
    with contextlib.suppress(OSError):
        for entry in directory.iterdir():
            match = _STAGING.match(entry.name)
            if match and int(match.group(1)) != os.getpid() and not _alive(int(match.group(1))):
                shutil.rmtree(entry, ignore_errors=True)


class Interrupts:
    """Ctrl-C during a console run, remembered even where a solver swallows it.

    CasADi turns a KeyboardInterrupt raised inside Ipopt or a rootfinder into a warning or
    a ``RuntimeError``, and the run would go on (or report "no answer"). While
    :meth:`watch` is active, SIGINT sets :attr:`seen` before raising KeyboardInterrupt;
    :meth:`RunOutput.commit` refuses to commit after it, and the console's guard ends the
    run with status 130 whatever became of the exception.
    """

    seen = False
    commits = 0

    @classmethod
    def _handler(cls, signum, frame):
        cls.seen = True
        if not _Deferred.active:
            raise KeyboardInterrupt

    @classmethod
    @contextlib.contextmanager
    def watch(cls):
        """Install the SIGINT handler for the block (main thread only); reset the record."""
        cls.seen, cls.commits = False, 0
        if threading.current_thread() is not threading.main_thread():
            yield
            return
        previous = signal.signal(signal.SIGINT, cls._handler)
        try:
            yield
        finally:
            signal.signal(signal.SIGINT, previous)


class _Deferred:
    active = False


@contextlib.contextmanager
def _interrupts_deferred():
    """During the block a Ctrl-C is only recorded (:class:`Interrupts`), not raised: the commit
    finishes whole and the guard reports the interrupt after it."""
    if Interrupts.seen:
        raise KeyboardInterrupt
    _Deferred.active = True
    try:
        yield
    finally:
        _Deferred.active = False


@contextlib.contextmanager
def _locked(directory: Path):
    """An exclusive ``flock`` on the directory itself for the block."""
    if fcntl is None:               # pragma: no cover
        yield
        return
    fd = os.open(directory, os.O_RDONLY)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        yield
    finally:
        os.close(fd)                # closing releases the lock


def _previous_files(directory: Path) -> list[str]:
    """The files a previous run of aerotraj wrote here and that are still exactly as it wrote them.

    A name qualifies only if the directory's result.json carries this program's
    ``"producer"`` marker, lists the name as a plain file name (no directory part) with a
    SHA-256 under ``"sha256"``, and the entry is a regular file (not a symlink) whose
    content still has that hash. Anything else — another program's result.json, a file
    the user edited or replaced, ``../x`` — is left alone.
    """
    try:
        record = json.loads((directory / MANIFEST).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return []
    if not (isinstance(record, dict) and isinstance(record.get("producer"), str)
            and record["producer"].startswith(_PRODUCER_PREFIX)):
        return []
    files, digests = record.get("files"), record.get("sha256")
    if not (isinstance(files, list) and isinstance(digests, dict)):
        return []
    own = []
    for name in files:
        if not (isinstance(name, str) and name == Path(name).name and name not in ("", ".", "..", MANIFEST)
                and isinstance(digests.get(name), str)):
            continue
        path = directory / name
        if path.is_symlink() or not path.is_file():
            continue
        try:
            if sha256_of(path) == digests[name]:
                own.append(name)
        except OSError:                 # unreadable: not provably ours, so kept
            continue
    return own


class RunOutput:
    """The files of one run in one directory (see the module docstring).

    Parameters
    ----------
    directory : str or Path
        The directory (created with its parents if missing).
    option : str
        The option that named it, for messages (``--out``, ``--export``).
    manifest : bool
        Write ``result.json`` listing the files at :meth:`commit` (``--out``); False for a
        directory of exported files only (``--export``).

    Raises
    ------
    OutputPathError
        The path is empty, is a file, or the directory cannot be created or written.
    """

    def __init__(self, directory, *, option: str = "--out", manifest: bool = True):
        if os.fspath(directory) == "":
            raise OutputPathError(option, directory, "an empty path; give a directory (--out . for the "
                                                     "current one)")
        self.directory, self.option, self.manifest = Path(directory), option, manifest
        if self.directory.exists() and not self.directory.is_dir():
            raise OutputPathError(option, directory, "exists and is not a directory; give a directory path")
        try:
            self.directory.mkdir(parents=True, exist_ok=True)
            self.staging = Path(tempfile.mkdtemp(prefix=f".aerotraj-run-{os.getpid()}-", dir=self.directory))
        except OSError as err:
            raise OutputPathError(option, directory, f"cannot create or write the directory "
                                                     f"({err.strerror or err}); give a writable "
                                                     f"directory") from None
        _remove_dead_staging(self.directory)
        self.names: list[str] = []
        self.committed: list[Path] = []
        _OPEN.add(self)

    def path(self, name: str):
        """Context manager: a temporary path to write ``name`` to; staged when the block succeeds.

        Parameters
        ----------
        name : str
            File name inside the directory (no sub-directories).

        Returns
        -------
        context manager
            Yields the path to write (any writer: ``savefig``, ``to_csv``); on success the
            complete file waits in the staging directory for :meth:`commit`.
        """
        if name != Path(name).name or name in ("", MANIFEST):
            raise ValueError(f"{name!r}: give a plain file name other than {MANIFEST}")
        if name not in self.names:
            self.names.append(name)
        return atomic_path(self.staging / name)

    def adopt(self) -> list[str]:
        """Stage the files a directory writer put straight into :attr:`staging` (an export).

        Returns
        -------
        list of str
            All staged names, in order.
        """
        for entry in sorted(self.staging.iterdir()):
            if entry.is_file() and not entry.name.startswith(".") and entry.name not in self.names:
                self.names.append(entry.name)
        return list(self.names)

    def commit(self, record: Mapping | None = None) -> dict | None:
        """Move the staged files into the directory and write ``result.json`` (see the module docstring).

        Parameters
        ----------
        record : mapping, optional
            The run's result (with ``manifest``); written with ``"files"`` appended.

        Returns
        -------
        dict or None
            The record exactly as written to ``result.json``, with ``"files"`` and
            ``"sha256"`` (None without a manifest).

        Raises
        ------
        ValueError
            A number in ``record`` is NaN or infinite (nothing is moved).
        FileWriteError
            The directory could not be written (the earlier result.json stays).
        """
        self.adopt()
        written, listed = None, set()
        if self.manifest:
            written = {**(record or {}), "producer": PRODUCER, "files": [*self.names, MANIFEST],
                       "sha256": {name: sha256_of(self.staging / name) for name in self.names}}
            check_finite(written)
            listed = set(written["files"])
            text = json.dumps(written, indent=2, allow_nan=False) + "\n"
        try:
            with _interrupts_deferred(), _locked(self.directory):
                stale = _previous_files(self.directory) if self.manifest else []
                for name in self.names:
                    os.replace(self.staging / name, self.directory / name)
                    self.committed.append(self.directory / name)
                Interrupts.commits += 1
                if self.manifest:
                    write_text(self.directory / MANIFEST, text)
                    self.committed.append(self.directory / MANIFEST)
                    for name in stale:
                        if name not in listed:
                            with contextlib.suppress(FileNotFoundError):
                                (self.directory / name).unlink()
        except FileWriteError:
            raise
        except OSError as err:
            raise FileWriteError(self.directory, err.strerror or str(err)) from None
        finally:
            self.discard()
        return written

    def discard(self) -> None:
        """Remove the staging directory and whatever is left in it (the earlier files stay)."""
        shutil.rmtree(self.staging, ignore_errors=True)
        _OPEN.discard(self)

    def __enter__(self) -> "RunOutput":
        return self

    def __exit__(self, *exc) -> None:
        self.discard()


#: Outputs opened and not yet committed or discarded (the console discards them on any exit).
_OPEN: set = set()


def discard_open() -> None:
    """Discard every output not committed: a run that stopped early leaves no staging behind."""
    for out in list(_OPEN):
        out.discard()


def open_output(path, option: str = "--out", *, manifest: bool = True) -> RunOutput | None:
    """A :class:`RunOutput` for ``path``, or None when the option was not given.

    Parameters
    ----------
    path : str, Path or None
        The option's value.
    option : str
        Its name, for messages.
    manifest : bool
        As for :class:`RunOutput`.

    Returns
    -------
    RunOutput or None
        Checked and ready (the directory exists and is writable).
    """
    return None if path is None else RunOutput(path, option=option, manifest=manifest)
