"""Many independent pieces of work, in this process or on a Dask cluster, results in order.

The applications that fly or trim many cases (dispersion, the flight envelope) split
their work into chunks and call :func:`map_chunks`: in-process by default, on a Dask
``LocalCluster`` of ``workers`` processes, or on an existing cluster at ``scheduler``.
Dask is an optional extra (``pip install 'aerotraj[distributed]'``); without it, asking
for workers or a scheduler says how to install it. The function and its chunks must be
picklable (module-level functions and plain data) to travel to other processes.
"""

from __future__ import annotations

import threading
from typing import Callable, Sequence

__all__ = ["map_chunks", "DistributedUnavailable"]

INSTALL = "pip install 'aerotraj[distributed]'"


class DistributedUnavailable(ImportError):
    """Dask distributed is needed for ``workers``/``scheduler`` but is not installed."""


def _client(workers, scheduler):
    try:
        from dask.distributed import Client, LocalCluster
    except ImportError:
        what = f"--scheduler {scheduler}" if scheduler is not None else f"--workers {workers}"
        raise DistributedUnavailable(f"{what} needs Dask distributed, which is not installed: {INSTALL} "
                                     f"(or run without workers, in this process)") from None
    if scheduler is not None:
        return _connect(Client, scheduler), None
    cluster = LocalCluster(n_workers=int(workers), threads_per_worker=1, processes=True,
                           dashboard_address=None, silence_logs=40)
    return Client(cluster), cluster


#: Seconds a scheduler address may take to answer as a Dask scheduler (Dask's own connect
#: timeout does not cover a server that accepts the connection and then says nothing).
CONNECT_SECONDS = 20.0


def _connect(Client, scheduler: str):
    """``Client(scheduler)``, or ConnectionError saying why the address is not a usable scheduler.

    The attempt runs in a daemon thread under :data:`CONNECT_SECONDS`: a server of another
    protocol either never answers (the attempt would hang) or answers bytes Dask reads as a
    frame length (a MemoryError of exbibytes); both are reported as "not a Dask scheduler".
    """
    box: dict = {}

    def attempt():
        try:
            box["client"] = Client(scheduler, timeout="10s")
        except BaseException as err:        # reported below, in the caller's thread
            box["error"] = err

    thread = threading.Thread(target=attempt, name="aerotraj-dask-connect", daemon=True)
    thread.start()
    thread.join(CONNECT_SECONDS)
    hint = "check the address (tcp://HOST:PORT of the Dask scheduler) and that the scheduler runs"
    if thread.is_alive():
        raise ConnectionError(f"the address {scheduler!r} did not answer as a Dask scheduler within "
                              f"{CONNECT_SECONDS:g} s; {hint}")
    err = box.get("error")
    if err is None:
        return box["client"]
    if isinstance(err, (OSError, TimeoutError)):
        raise ConnectionError(f"cannot reach the Dask scheduler at {scheduler!r} ({err}); {hint}") from None
    if isinstance(err, Exception):
        raise ConnectionError(f"the address {scheduler!r} answered, but not as a Dask scheduler "
                              f"({type(err).__name__}); {hint}") from None
    raise err


def map_chunks(fn: Callable, chunks: Sequence, *, workers: int | None = None, scheduler: str | None = None,
               progress: Callable[[int, int], None] | None = None) -> list:
    """``[fn(c) for c in chunks]``, in this process or on Dask workers, in the order of ``chunks``.

    Parameters
    ----------
    fn : callable
        Work on one chunk; for Dask, a picklable (module-level) function.
    chunks : sequence
        The pieces of work (picklable for Dask).
    workers : int, optional
        Start a Dask ``LocalCluster`` with this many single-threaded worker processes
        for the call (closed afterwards).
    scheduler : str, optional
        Address of an existing Dask scheduler (``tcp://host:8786``) to run on instead.
    progress : callable, optional
        ``progress(done, total)`` after each finished chunk (finishing order).

    Returns
    -------
    list
        ``fn(chunk)`` for each chunk, in the order of ``chunks`` whatever the order they
        finished in.

    Raises
    ------
    ValueError
        ``workers`` is not a positive integer, or both ``workers`` and ``scheduler`` are given.
    DistributedUnavailable
        Dask is needed and missing (the message gives the install command).
    """
    chunks = list(chunks)
    if workers is not None and scheduler is not None:
        raise ValueError("give workers= (a local cluster) or scheduler= (an existing one), not both")
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise ValueError(f"workers must be a positive integer, got {workers!r}")
    total = len(chunks)
    if workers is None and scheduler is None:
        results = []
        for i, chunk in enumerate(chunks):
            results.append(fn(chunk))
            if progress is not None:
                progress(i + 1, total)
        return results
    from dask.distributed import as_completed

    client, cluster = _client(workers, scheduler)
    try:
        futures = client.map(fn, chunks, pure=False)
        index = {f.key: i for i, f in enumerate(futures)}
        results = [None] * total
        for done, future in enumerate(as_completed(futures), start=1):
            results[index[future.key]] = future.result()
            if progress is not None:
                progress(done, total)
        return results
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
