"""JSBSim ``<table>`` elements read into :class:`aerotraj.tables.Table`.

A JSBSim table has one to three independent variables (``lookup="row"``, ``"column"``,
``"table"``). Its ``<tableData>`` is a column of ``key value`` rows (1-D), a first line
of column keys followed by ``row-key values...`` lines (2-D), or one such 2-D block per
``<tableData breakPoint="...">`` (3-D). JSBSim interpolates linearly in each variable
and holds the end values outside the breakpoints, which is
``Table(..., method="linear", extrapolate="clamp")``; ``method="cubic"`` or ``"pchip"``
give smooth tables for optimisation. A smooth method needs enough breakpoints on every
axis (cubic 4, pchip 3): a table with fewer on some axis takes the smoothest method its
breakpoints allow (pchip, else linear: two or three points define no cubic).
"""

from __future__ import annotations

import re

import numpy as np

from .xml import Node

__all__ = ["TABLE_METHODS", "read_table"]

#: Interpolation methods offered: JSBSim's own ("linear") and smooth ones for optimisation.
TABLE_METHODS = ("linear", "cubic", "pchip")


def _rows(data: Node) -> list[list[float]]:
    rows = []
    for offset, line in enumerate(data.text.splitlines()):
        words = line.split("#")[0].split()
        if not words:
            continue
        try:
            rows.append([float(w) for w in words])
        except ValueError:
            where = f"{data.file}:{data.line + offset}"
            raise Node(data.tag, data.attrib, data.file, data.line + offset).error(
                f"table data must be numbers, got {line.strip()!r} (at {where})") from None
    if not rows:
        raise data.error("empty <tableData>: give the table's breakpoints and values")
    return rows


def _grid_2d(data: Node) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rows = _rows(data)
    columns = np.array(rows[0])
    keys, values = [], []
    for r in rows[1:]:
        if len(r) != len(columns) + 1:
            raise data.error(f"a 2-D table row must hold a row key and {len(columns)} values "
                             f"(one per column key), got {len(r)} numbers in row {r[:3]}...")
        keys.append(r[0])
        values.append(r[1:])
    if not keys:
        raise data.error("a 2-D table needs a line of column keys and at least one row")
    return np.array(keys), columns, np.array(values)


def _increasing(node: Node, keys: np.ndarray, what: str) -> None:
    if np.any(np.diff(keys) <= 0):
        raise node.error(f"the {what} breakpoints must increase strictly, got {keys.tolist()}")


def read_table(node: Node, name: str, method: str):
    """The :class:`~aerotraj.tables.Table` of a ``<table>`` element and its lookup order.

    Parameters
    ----------
    node : Node
        The ``<table>`` element.
    name : str
        Name for the table (the enclosing function's).
    method : {"linear", "cubic", "pchip"}
        Interpolation method; ``"linear"`` is JSBSim's.

    Returns
    -------
    (callable, list of Node)
        The table (a :class:`~aerotraj.tables.Table`, or for a 3-D table whose blocks
        have different grids the blend of its blocks' tables) and its
        ``<independentVar>`` elements in the order row, column, table.

    Raises
    ------
    JSBSimError
        On a table whose shape does not match its independent variables, or whose
        breakpoints do not increase.
    """
    name = re.sub(r"[^A-Za-z0-9]+", "_", name).strip("_") or "table"
    order = {"row": 0, "column": 1, "table": 2}
    ivars = node.findall("independentVar")
    slots: dict[int, Node] = {}
    for iv in ivars:
        lookup = iv.attrib.get("lookup", "row")
        if lookup not in order:
            raise iv.error(f"lookup={lookup!r}: use 'row', 'column' or 'table'")
        slots[order[lookup]] = iv
    dims = len(slots)
    if dims == 0 or sorted(slots) != list(range(dims)):
        raise node.error("a table needs independentVar elements with lookup 'row' "
                         "(1-D), 'row' and 'column' (2-D) or all three (3-D)")
    datas = node.findall("tableData")
    if not datas:
        raise node.error("a table needs <tableData>")
    if dims == 1:
        rows = _rows(datas[0])
        if any(len(r) != 2 for r in rows):
            raise datas[0].error("a 1-D table needs two numbers per line (key value)")
        keys = np.array([r[0] for r in rows])
        _increasing(datas[0], keys, "row")
        grid, values = (keys,), np.array([r[1] for r in rows])
    elif dims == 2:
        if len(datas) != 1:
            raise node.error("a 2-D table has one <tableData>; with breakPoint blocks it "
                             "needs a third independentVar (lookup=\"table\")")
        keys, columns, values = _grid_2d(datas[0])
        _increasing(datas[0], keys, "row")
        _increasing(datas[0], columns, "column")
        grid = (keys, columns)
    else:
        blocks = []
        for d in datas:
            if "breakPoint" not in d.attrib:
                raise d.error("a 3-D table needs breakPoint=\"...\" on each <tableData>")
            blocks.append((float(d.attrib["breakPoint"]), *_grid_2d(d), d))
        breaks = np.array([b[0] for b in blocks])
        _increasing(node, breaks, "table (breakPoint)")
        for b in blocks:
            _increasing(b[4], b[1], "row")
            _increasing(b[4], b[2], "column")
        keys, columns = blocks[0][1], blocks[0][2]
        if all(b[1].shape == keys.shape and b[2].shape == columns.shape and np.all(b[1] == keys)
               and np.all(b[2] == columns) for b in blocks):
            grid = (keys, columns, breaks)
            values = np.stack([b[3] for b in blocks], axis=-1)
        else:
            return _blended(node, name, blocks, breaks, method), [slots[i] for i in range(dims)]
    return _build(node, name, grid, values, method), [slots[i] for i in range(dims)]


def _method_for(grid, method: str) -> str:
    """The smoothest method up to ``method`` that every axis of ``grid`` has breakpoints for."""
    from ...tables import FEWEST_BREAKPOINTS

    order = {"cubic": ("cubic", "pchip", "linear"), "pchip": ("pchip", "linear"), "linear": ("linear",)}[method]
    fewest = min(len(g) for g in grid)
    return next((m for m in order if fewest >= FEWEST_BREAKPOINTS[m]), "linear")


def _build(node: Node, name, grid, values, method):
    from ...tables import Table, TableError

    try:
        return Table(name, grid, values, method=_method_for(grid, method), extrapolate="clamp")
    except TableError as exc:
        raise node.error(str(exc)) from None


def _blended(node, name, blocks, breaks, method):
    """A 3-D table whose breakpoint blocks have different grids.

    ``f(x, y, z) = Σ_k φ_k(z) f_k(x, y)`` with ``φ_k`` the table over the breakpoints of
    the k-th unit vector (for ``"linear"``, JSBSim's hat functions: the same linear
    interpolation between the two neighbouring blocks, clamped outside).
    """
    layers = [_build(b[4], f"{name}_{k}", (b[1], b[2]), b[3], method) for k, b in enumerate(blocks)]
    weights = [_build(node, f"{name}_w{k}", (breaks,), np.eye(len(breaks))[k], method)
               for k in range(len(breaks))]

    def evaluate(x, y, z):
        return sum((w(z) * t(x, y) for w, t in zip(weights, layers)), 0.0)
    return evaluate
