"""JSBSim ``<table>`` elements read into :class:`aerotraj.tables.Table`.

A JSBSim table has one to three independent variables (``lookup="row"``, ``"column"``,
``"table"``). Its ``<tableData>`` is a column of ``key value`` rows (1-D), a first line
of column keys followed by ``row-key values...`` lines (2-D), or one such 2-D block per
``<tableData breakPoint="...">`` (3-D). JSBSim interpolates linearly in each variable
and holds the end values outside the breakpoints, which is
``Table(..., method="linear", extrapolate="clamp")``; ``method="cubic"`` or ``"pchip"``
give smooth tables for optimisation.
"""

from __future__ import annotations

import numpy as np

from .xml import Node

__all__ = ["read_table", "TABLE_METHODS"]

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
    (Table, list of Node)
        The table and its ``<independentVar>`` elements in the order row, column, table.

    Raises
    ------
    JSBSimError
        On a table whose shape does not match its independent variables, or whose
        breakpoints do not increase.
    """
    from ...tables import Table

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
        keys, columns = blocks[0][1], blocks[0][2]
        for b in blocks[1:]:
            if b[1].shape != keys.shape or b[2].shape != columns.shape or \
                    np.any(b[1] != keys) or np.any(b[2] != columns):
                raise b[4].error("the breakPoint blocks of this 3-D table use different row or "
                                 "column breakpoints; the importer needs one grid for all blocks")
        _increasing(blocks[0][4], keys, "row")
        _increasing(blocks[0][4], columns, "column")
        grid = (keys, columns, breaks)
        values = np.stack([b[3] for b in blocks], axis=-1)
    table = Table(name, grid, values, method=method, extrapolate="clamp")
    return table, [slots[i] for i in range(dims)]
