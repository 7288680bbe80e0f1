"""Compiled C kernels of CasADi functions, cached on disk across processes.

:func:`compile_kernel` generates C for a set of CasADi functions (``CodeGenerator``),
appends a hand-written driver, compiles the file with the system C compiler into a
shared library and loads it with :mod:`ctypes` (whose calls release the GIL, so threads
run kernels in parallel). The library's file name holds a SHA-256 hash of the C source,
the compiler and its flags, and one of its own content: a second process (a Dask worker,
the next run) finds it and loads it in milliseconds; a changed model or driver is a new
hash. Processes compiling the same kernel at once each write a complete file
(:func:`aerotraj.files.atomic_path`) named by its content, and the index last.

The cache directory is ``$AEROTRAJ_CACHE/kernels`` or ``~/.cache/aerotraj/kernels``. Code is
only ever loaded from a directory this user owns, that is no symlink and that no one else
may write: the cache is created with mode 0700, and an existing one is checked (owner,
mode; a looser mode on the user's own directory is tightened to 0700) before anything is
loaded from it. The full SHA-256 of each library is recorded in an index beside it
(``NAME-SOURCEHASH.sha256``) when it is built and checked before it is loaded: a
truncated, empty or replaced library is rebuilt, with a one-line notice on stderr, never
loaded. If the cache cannot be used (not writable, owned by someone else, a symlink), the
kernels of this process are compiled into a private temporary directory
(``tempfile.mkdtemp``: unpredictable, mode 0700, removed at exit), with a one-line notice.

The compiler is ``$CC`` or ``gcc``. The flags keep IEEE arithmetic (no ``-ffast-math``,
no contraction of ``a*b + c`` into FMA): the same source gives the same bits on every
x86-64 machine.
"""

from __future__ import annotations

import atexit
import ctypes
import functools
import hashlib
import os
import shutil
import stat
import subprocess
import sys
import tempfile
import threading
from pathlib import Path

import casadi as ca

from ..files import atomic_path, sha256_of, write_text

__all__ = ["CompilerUnavailable", "FLAGS", "cache_dir", "compile_kernel"]

#: Compiler flags: optimised, IEEE-exact (``-ffp-contract=off``), ``sin``/``cos`` free to pair.
FLAGS = ("-O3", "-fno-math-errno", "-ffp-contract=off", "-shared", "-fPIC")

_LOADED: dict = {}
_LOCK = threading.Lock()


class CompilerUnavailable(RuntimeError):
    """No C compiler to build a kernel (the message says what to install or set)."""


def cache_dir() -> Path:
    """The kernel cache: ``$AEROTRAJ_CACHE`` or ``~/.cache/aerotraj``, subfolder ``kernels``."""
    root = os.environ.get("AEROTRAJ_CACHE") or os.path.join(os.path.expanduser("~"), ".cache", "aerotraj")
    return Path(root) / "kernels"


def _compiler() -> str:
    cc = os.environ.get("CC", "gcc")
    path = shutil.which(cc)
    if path is None:
        raise CompilerUnavailable(f"the batch engine compiles its kernel with a C compiler, but {cc!r} is not "
                                  f"on PATH: install gcc (apt-get install gcc) or set CC, or use "
                                  f"simulate_batch (CVODES, no compiler needed)")
    return path


@functools.lru_cache(maxsize=None)
def _version(cc: str) -> str:
    """The compiler's ``--version`` text (part of the kernel hash), once per process."""
    try:
        return subprocess.run([cc, "--version"], capture_output=True, text=True, timeout=30).stdout
    except (OSError, subprocess.SubprocessError):
        return cc


def _notice(text: str) -> None:
    print(f"aerotraj: {text}", file=sys.stderr)


def _private(folder: Path) -> str | None:
    """Make ``folder`` (and missing parents) with mode 0700; why it cannot hold code, or None.

    The folder must be a real directory (no symlink) owned by this user; a looser mode than
    0700 is tightened (the user owns it). The per-library hashes guard what is inside.
    """
    try:
        folder.mkdir(mode=0o700, parents=True, exist_ok=True)
        info = os.lstat(folder)
    except OSError as err:
        return f"cannot create it ({err.strerror or err})"
    if stat.S_ISLNK(info.st_mode) or not stat.S_ISDIR(info.st_mode):
        return "it is a symlink or not a directory"
    if hasattr(os, "getuid") and info.st_uid != os.getuid():
        return f"it belongs to another user (uid {info.st_uid})"
    if stat.S_IMODE(info.st_mode) != 0o700:
        try:
            os.chmod(folder, 0o700)
        except OSError as err:
            return f"cannot make it private ({err.strerror or err})"
    if not os.access(folder, os.W_OK | os.X_OK):
        return "it is not writable"
    return None


_PRIVATE_FALLBACK: list = []


def _cache_folder() -> Path:
    """The checked cache (:func:`cache_dir`), or this process's private temporary folder."""
    folder = cache_dir()
    reason = _private(folder)
    if reason is None:
        return folder
    if not _PRIVATE_FALLBACK:
        fallback = Path(tempfile.mkdtemp(prefix="aerotraj-kernels-"))
        atexit.register(shutil.rmtree, fallback, True)
        _PRIVATE_FALLBACK.append(fallback)
        _notice(f"the kernel cache {folder} is not used: {reason}; compiling into {fallback} for this run "
                f"(set AEROTRAJ_CACHE to a directory of yours)")
    return _PRIVATE_FALLBACK[0]


def _recorded(index: Path) -> Path | None:
    """The library an index names, if it is there with the SHA-256 the index records (else None,
    with a notice when a library was there but damaged or replaced)."""
    try:
        recorded = index.read_text(encoding="ascii").strip()
    except (OSError, UnicodeDecodeError):
        return None                     # never built here (or the index unreadable): build
    lib = index.with_name(f"{index.stem}-{recorded[:16]}.so")
    try:
        actual = sha256_of(lib)
    except OSError:
        actual = None
    if actual == recorded and len(recorded) == 64:
        return lib
    _notice(f"the cached kernel {lib} does not match its recorded SHA-256 (missing, truncated, empty or "
            f"replaced); rebuilding it")
    return None


def compile_kernel(name: str, functions: list, driver: str) -> ctypes.CDLL:
    """The loaded shared library of ``functions`` (CasADi C code) plus ``driver`` (C).

    Parameters
    ----------
    name : str
        Prefix of the library's file name.
    functions : list of casadi.Function
        Generated into one C file (each callable from the driver under its name).
    driver : str
        C source appended to the generated code (the exported entry points).

    Returns
    -------
    ctypes.CDLL
        The library (loaded once per process and path).

    Raises
    ------
    CompilerUnavailable
        No C compiler.
    RuntimeError
        The compiler failed (its message is included).
    """
    gen = ca.CodeGenerator(name, {"with_header": False})
    for fn in functions:
        gen.add(fn)
    source = gen.dump() + "\n" + driver
    cc = _compiler()
    digest = hashlib.sha256("\0".join([source, _version(cc), *FLAGS]).encode()).hexdigest()[:20]
    with _LOCK:
        folder = _cache_folder()
        index = folder / f"{name}-{digest}.sha256"
        lib = _recorded(index)
        if lib is None:
            c_file = write_text(folder / f"{name}-{digest}.c", source)
            with tempfile.TemporaryDirectory(dir=folder, prefix=".build-") as build:
                out = Path(build) / "kernel.so"
                done = subprocess.run([cc, *FLAGS, str(c_file), "-o", str(out), "-lm"], capture_output=True,
                                      text=True)
                if done.returncode != 0:
                    raise RuntimeError(f"compiling the kernel {c_file} with {cc} failed:\n{done.stderr[-2000:]}")
                built = sha256_of(out)
                # named by its own content: processes building at once never see each other's half
                lib = folder / f"{name}-{digest}-{built[:16]}.so"
                with atomic_path(lib, suffix=".so") as tmp:
                    shutil.copyfile(out, tmp)
            write_text(index, built + "\n")
        if lib not in _LOADED:
            _LOADED[lib] = ctypes.CDLL(str(lib))
        return _LOADED[lib]
