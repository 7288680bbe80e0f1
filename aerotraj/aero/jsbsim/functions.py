"""JSBSim function trees (``<function>``) translated into CasADi expressions.

A function is a tree of operations whose leaves are numbers (``<value>``, ``<v>``),
properties (``<property>``, ``<p>``, a leading ``-`` negates) and tables. Every
operation of JSBSim's function reference that has a closed form is translated; the
random ones (``random``, ``urandom``) and those with memory (``integrate``-like
components live in the FCS, not here) raise an error naming the element.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import casadi as ca

from .tables import read_table
from .xml import Node

__all__ = ["OPERATIONS", "function_expression"]


def _fold(op):
    def apply(args):
        out = args[0]
        for a in args[1:]:
            out = op(out, a)
        return out
    return apply


def _integer(x):
    """The integer part of x, rounded toward zero."""
    return ca.sign(x) * ca.floor(ca.fabs(x))


def _truth(x):
    return x != 0


#: Operation name -> (least number of arguments, most (None: any), function of the list).
OPERATIONS: dict[str, tuple[int, int | None, Callable]] = {
    "product": (1, None, _fold(lambda a, b: a * b)),
    "sum": (1, None, _fold(lambda a, b: a + b)),
    "difference": (1, None, _fold(lambda a, b: a - b)),
    "quotient": (2, 2, lambda a: a[0] / a[1]),
    "pow": (2, 2, lambda a: a[0] ** a[1]),
    "atan2": (2, 2, lambda a: ca.atan2(a[0], a[1])),
    "min": (1, None, _fold(ca.fmin)),
    "max": (1, None, _fold(ca.fmax)),
    "avg": (1, None, lambda a: sum(a[1:], a[0]) / len(a)),
    "fraction": (1, 1, lambda a: a[0] - _integer(a[0])),
    "mod": (2, 2, lambda a: ca.fmod(a[0], a[1])),
    "fmod": (2, 2, lambda a: ca.fmod(a[0], a[1])),
    "integer": (1, 1, lambda a: _integer(a[0])),
    "floor": (1, 1, lambda a: ca.floor(a[0])),
    "ceil": (1, 1, lambda a: ca.ceil(a[0])),
    "abs": (1, 1, lambda a: ca.fabs(a[0])),
    "sign": (1, 1, lambda a: ca.if_else(a[0] < 0, -1.0, 1.0)),
    "sqrt": (1, 1, lambda a: ca.sqrt(a[0])),
    "exp": (1, 1, lambda a: ca.exp(a[0])),
    "ln": (1, 1, lambda a: ca.log(a[0])),
    "log2": (1, 1, lambda a: ca.log(a[0]) / math.log(2.0)),
    "log10": (1, 1, lambda a: ca.log10(a[0])),
    "sin": (1, 1, lambda a: ca.sin(a[0])),
    "cos": (1, 1, lambda a: ca.cos(a[0])),
    "tan": (1, 1, lambda a: ca.tan(a[0])),
    "asin": (1, 1, lambda a: ca.asin(a[0])),
    "acos": (1, 1, lambda a: ca.acos(a[0])),
    "atan": (1, 1, lambda a: ca.atan(a[0])),
    "toradians": (1, 1, lambda a: a[0] * (math.pi / 180.0)),
    "todegrees": (1, 1, lambda a: a[0] * (180.0 / math.pi)),
    "lt": (2, 2, lambda a: ca.if_else(a[0] < a[1], 1.0, 0.0)),
    "le": (2, 2, lambda a: ca.if_else(a[0] <= a[1], 1.0, 0.0)),
    "gt": (2, 2, lambda a: ca.if_else(a[0] > a[1], 1.0, 0.0)),
    "ge": (2, 2, lambda a: ca.if_else(a[0] >= a[1], 1.0, 0.0)),
    "eq": (2, 2, lambda a: ca.if_else(a[0] == a[1], 1.0, 0.0)),
    "nq": (2, 2, lambda a: ca.if_else(a[0] != a[1], 1.0, 0.0)),
    "not": (1, 1, lambda a: ca.if_else(_truth(a[0]), 0.0, 1.0)),
    "and": (1, None, _fold(lambda x, y: ca.if_else(ca.logic_and(_truth(x), _truth(y)), 1.0, 0.0))),
    "or": (1, None, _fold(lambda x, y: ca.if_else(ca.logic_or(_truth(x), _truth(y)), 1.0, 0.0))),
    "ifthen": (3, 3, lambda a: ca.if_else(_truth(a[0]), a[1], a[2])),
    "switch": (2, None, lambda a: _switch(a[0], a[1:])),
}


def _switch(index, choices):
    out = choices[-1]
    for i in range(len(choices) - 2, -1, -1):
        out = ca.if_else(index < i + 0.5, choices[i], out)      # JSBSim rounds the index down
    return out


def function_expression(node: Node, prop: Callable[[str, Node], ca.SX], table_method: str,
                        name: str = "") -> ca.SX:
    """The CasADi expression of a ``<function>`` element (or of one of its operations).

    Parameters
    ----------
    node : Node
        The ``<function>`` element, or an operation inside one.
    prop : callable
        ``prop(name, node) -> SX``: the expression of a property, ``node`` the element
        that reads it (for error messages).
    table_method : {"linear", "cubic", "pchip"}
        Interpolation method of the tables (JSBSim's is ``"linear"``).
    name : str
        Name of the enclosing function (names the tables).

    Raises
    ------
    JSBSimError
        On an unknown operation, a wrong number of arguments, a malformed number or table.
    """
    tag = node.tag
    if tag == "function":
        name = node.attrib.get("name", name)
        parts = node.elements()
        if len(parts) != 1:
            raise node.error(f"a function holds exactly one operation, got {len(parts)} "
                             f"({', '.join(p.tag for p in parts) or 'none'})")
        return function_expression(parts[0], prop, table_method, name)
    if tag in ("value", "v"):
        return ca.SX(node.number())
    if tag in ("property", "p"):
        return _property(node.text.strip(), node, prop)
    if tag == "table":
        table, ivars = read_table(node, name or node.attrib.get("name", "table"), table_method)
        return table(*[_property(iv.text.strip(), iv, prop) for iv in ivars])
    if tag not in OPERATIONS:
        raise node.error(f"function operation <{tag}> is not supported by the importer "
                         f"(supported: {', '.join(sorted(OPERATIONS))}, value, property, table)")
    least, most, apply = OPERATIONS[tag]
    args = [function_expression(c, prop, table_method, name) for c in node.elements()]
    if len(args) < least or (most is not None and len(args) > most):
        want = f"{least}" if least == most else f"at least {least}" if most is None else f"{least} to {most}"
        raise node.error(f"<{tag}> takes {want} arguments, got {len(args)}")
    return apply(args)


def _property(text: str, node: Node, prop) -> ca.SX:
    if not text:
        raise node.error("empty property name")
    if text.startswith("-"):
        return -prop(text[1:].strip(), node)
    return prop(text, node)
