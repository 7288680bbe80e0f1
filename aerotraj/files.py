"""Atomic file writes: a file is either the old one or the complete new one, never half.

Every file the package writes (result.json, trajectory CSV/JSON, figures, exports) goes
through :func:`atomic_path`: the content is written to a temporary file in the target's
own directory (so the final rename never crosses a file system), flushed to disk, and
renamed over the target with :func:`os.replace`, which POSIX makes atomic. A run that is
interrupted (Ctrl-C, SIGKILL, an exception in the writer) leaves the previous file as it
was and no partial one; a reader polling the target sees the old or the new content.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import tempfile
from pathlib import Path

__all__ = ["atomic_path", "write_text", "write_bytes", "sha256_of", "FileWriteError"]


class FileWriteError(OSError):
    """A file could not be written: the message names the path and the reason.

    Parameters
    ----------
    path : str or Path
        The file that could not be written.
    reason : str
        Why (the operating system's words) and what to do.
    """

    def __init__(self, path, reason: str):
        super().__init__(f"cannot write {os.fspath(path)!r}: {reason}")
        self.path = Path(path)


@contextlib.contextmanager
def atomic_path(path, *, suffix: str | None = None):
    """Yield a temporary path beside ``path``; rename it onto ``path`` when the block succeeds.

    The writer inside the block writes the whole file to the yielded path (by name, so
    any library can do it: ``savefig``, ``numpy.savez``, ``Function.save``). If the block
    raises, the temporary file is removed and ``path`` is untouched.

    Parameters
    ----------
    path : str or Path
        The file to (re)write; its directory must exist.
    suffix : str, optional
        Suffix of the temporary file (default: that of ``path``), for writers that pick
        the format from the name.

    Yields
    ------
    Path
        The temporary file to write.

    Raises
    ------
    FileWriteError
        The directory is missing, read-only or full (with the path and the reason).
    """
    path = Path(path)
    if path.name == "":
        raise FileWriteError(path, "the path names no file")
    directory = path.parent
    try:
        fd, name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=path.suffix if suffix is None else suffix,
                                   dir=directory)
    except FileNotFoundError:
        raise FileWriteError(path, f"the directory {os.fspath(directory)!r} does not exist") from None
    except PermissionError:
        raise FileWriteError(path, f"no permission to write in {os.fspath(directory)!r}; choose another "
                                   f"directory") from None
    except OSError as err:
        raise FileWriteError(path, err.strerror or str(err)) from None
    os.close(fd)
    tmp = Path(name)
    try:
        yield tmp
        _fsync(tmp)
        os.chmod(tmp, 0o666 & ~_UMASK)
        os.replace(tmp, path)
    except BaseException as err:
        with contextlib.suppress(OSError):
            tmp.unlink()
        if isinstance(err, OSError) and not isinstance(err, FileWriteError):
            raise FileWriteError(path, err.strerror or str(err)) from None
        raise


def _fsync(path: Path) -> None:
    with open(path, "rb+") as fh:
        os.fsync(fh.fileno())


def _read_umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


#: The process's umask, read once at import (reading it means setting it, which is not
#: thread-safe): temporary files are created 0600 and get the mode a plain open() would.
_UMASK = _read_umask()


def write_text(path, text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically (see :func:`atomic_path`).

    Parameters
    ----------
    path : str or Path
        Target file.
    text : str
        Its whole content.

    Returns
    -------
    Path
        ``path``.
    """
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8", newline="")
    return Path(path)


def write_bytes(path, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically (see :func:`atomic_path`).

    Parameters
    ----------
    path : str or Path
        Target file.
    data : bytes
        Its whole content.

    Returns
    -------
    Path
        ``path``.
    """
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)
    return Path(path)


def sha256_of(path) -> str:
    """The SHA-256 of a file's content, as hexadecimal (read in 1 MiB blocks).

    Parameters
    ----------
    path : str or Path
        The file.

    Returns
    -------
    str
        64 hexadecimal digits.
    """
    digest = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()
