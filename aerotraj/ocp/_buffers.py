"""Calling a CasADi Function on NumPy arrays without converting them to ``DM``.

A plain call converts every argument to a ``DM`` and every result back (about 15–30 µs
each for a few hundred numbers, as much as a Newton step here). ``Function.buffer()``
evaluates on memory the caller owns instead; :class:`BufferedCall` keeps the argument
arrays alive for the call and the result arrays preallocated.
"""

from __future__ import annotations

import casadi as ca
import numpy as np


class BufferedCall:
    """``f(*args)`` on NumPy arrays through ``f.buffer()``; results are fresh dense arrays.

    Parameters
    ----------
    f : casadi.Function
        Its inputs are all set on every call (a missing input would read as zeros).
    """

    def __init__(self, f: ca.Function):
        self.function = f
        sparse = [f.name_out(i) for i in range(f.n_out()) if not f.sparsity_out(i).is_dense()]
        if sparse:
            raise ValueError(f"{f.name()}: output {sparse[0]!r} is sparse; densify it for a BufferedCall")
        self._buffer, self._trigger = f.buffer()
        self._shapes = [f.size_out(i) for i in range(f.n_out())]
        self._out = [np.zeros(f.nnz_out(i)) for i in range(f.n_out())]
        for i, out in enumerate(self._out):
            self._buffer.set_res(i, memoryview(out))
        self._sizes = [f.nnz_in(i) for i in range(f.n_in())]
        self._args = [None] * f.n_in()

    def __call__(self, *args) -> list[np.ndarray]:
        """Evaluate; each result is a copy, shaped like the output (column-major)."""
        for i, (arg, size) in enumerate(zip(args, self._sizes)):
            a = np.ascontiguousarray(arg, dtype=float).reshape(-1)
            if a.size != size:
                raise ValueError(f"{self.function.name()}: input {i} has {a.size} values, expected {size}")
            self._args[i] = a                       # alive until the next call
            self._buffer.set_arg(i, memoryview(a))
        self._trigger()
        return [out.reshape(shape, order="F").copy() if shape[1] > 1 else out.copy()
                for out, shape in zip(self._out, self._shapes)]

    def named(self, **args) -> dict:
        """Evaluate with every input given by name; the results by name."""
        names = self.function.name_in()
        missing = [n for n in names if n not in args]
        if missing or len(args) != len(names):
            raise ValueError(f"{self.function.name()}: give exactly the inputs {names}, got {sorted(args)}")
        return dict(zip(self.function.name_out(), self(*[args[n] for n in names])))

    def stats(self) -> dict:
        """The function's statistics of the last call."""
        return self._buffer.stats()
