"""``<aerodynamics>``: the axes' functions summed into the body force and moment at the CG.

JSBSim's axes (FGAerodynamics): forces in wind axes (``DRAG SIDE LIFT``, drag and lift
positive aft and up), body axes (``X Y Z``, or ``AXIAL SIDE NORMAL`` positive aft and
up), or with ``frame="STABILITY"``/``"WIND"``; moments ``ROLL PITCH YAW`` in body axes
or the frame given. With ``T_wb`` the wind → body rotation

    T_wb = [[cα cβ, −cα sβ, −sα], [sβ, cβ, 0], [sα cβ, −sα sβ, cα]]

(stability → body: β = 0), the body force is ``F = T_wb (−D, S, −L)`` and the moment
about the CG ``M = M_rp + r_rp × F``, ``r_rp`` the reference point (shifted by
``aero_ref_pt_shift_x`` chords aft) from the CG in body axes. Functions marked
``apply_at_cg="true"`` add their force at the CG, without a moment.

The lift coefficient squared (``aero/cl-squared``) is ``(L/(q̄ S))²`` of the total force;
JSBSim takes it from the previous time step, which at a steady state is the same number.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import casadi as ca

from .xml import Node

__all__ = ["Aerodynamics", "read_aerodynamics"]

_INDEX = {"DRAG": 0, "SIDE": 1, "LIFT": 2, "AXIAL": 0, "NORMAL": 2, "X": 0, "Y": 1, "Z": 2,
          "ROLL": 3, "PITCH": 4, "YAW": 5}


@dataclass(frozen=True)
class Aerodynamics:
    """The translated ``<aerodynamics>`` element.

    Attributes
    ----------
    axes : tuple of (int, Node, bool)
        Each axis function: axis index (0–2 force, 3–5 moment), element, applied at CG.
    force_frame, moment_frame : str
        ``"wind"``, ``"body"``, ``"axial"`` (body, X and Z negated) or ``"stability"``.
    functions : dict of str to Node
        Every named function (helpers and axis functions) by property name.
    declared : dict of str to (float, Node)
        ``<property value=...>`` declarations.
    shift : Node or None
        The ``aero_ref_pt_shift_x`` function.
    alpha_limits : tuple of float or None
        ``alphalimits`` (min, max) [rad].
    """

    axes: tuple
    force_frame: str
    moment_frame: str
    functions: dict
    declared: dict
    shift: Node | None
    alpha_limits: tuple | None

    def forces(self, prop: Callable[[str, Node], ca.SX], build, alpha, beta, r_rp, cbar):
        """Body force [lbf] and moment about the CG [ft·lbf] as SX 3-vectors.

        Parameters
        ----------
        prop : callable
            Property resolver (:class:`~aerotraj.aero.jsbsim.properties.Properties`).
        build : callable
            ``build(node, prop) -> SX`` of a function element.
        alpha, beta : casadi.SX
            Angle of attack and sideslip [rad].
        r_rp : numpy.ndarray
            Aerodynamic reference point from the CG, body axes [ft].
        cbar : float
            Chord [ft] (scales the reference-point shift).
        """
        native = [ca.SX(0.0) for _ in range(6)]
        at_cg = [ca.SX(0.0) for _ in range(3)]
        for index, node, cg in self.axes:
            name = node.attrib.get("name")
            value = prop(name, node) if name else build(node, prop)
            if cg:
                at_cg[index] += value
            else:
                native[index] += value
        F = self._to_body(self.force_frame, ca.vertcat(*native[:3]), alpha, beta)
        F_cg = self._to_body(self.force_frame, ca.vertcat(*at_cg), alpha, beta)
        M_rp = self._to_body(self.moment_frame, ca.vertcat(*native[3:]), alpha, beta, moment=True)
        dx = build(self.shift, prop) * cbar if self.shift is not None else 0.0
        r = ca.vertcat(r_rp[0] - dx, r_rp[1], r_rp[2])
        return F + F_cg, M_rp + ca.cross(r, F)

    def lift(self, prop: Callable[[str, Node], ca.SX], build, alpha) -> ca.SX:
        """The lift [lbf] of the total aerodynamic force, reading only the axes it needs.

        In wind or stability axes the lift is the LIFT (Z) axis itself; in body axes it is
        ``−(−sin α F_x + cos α F_z)``. A lift that reads ``aero/cl-squared`` is a cycle.

        Parameters
        ----------
        prop : callable
            Property resolver.
        build : callable
            ``build(node, prop) -> SX`` of a function element.
        alpha : casadi.SX
            Angle of attack [rad].
        """
        def axis_sum(index):
            total = ca.SX(0.0)
            for i, node, _ in self.axes:
                if i == index:
                    name = node.attrib.get("name")
                    total += prop(name, node) if name else build(node, prop)
            return total

        if self.force_frame in ("wind", "stability"):
            return axis_sum(2)
        sign = -1.0 if self.force_frame == "axial" else 1.0
        return -(-ca.sin(alpha) * sign * axis_sum(0) + ca.cos(alpha) * sign * axis_sum(2))

    @staticmethod
    def _to_body(frame, v, alpha, beta, moment=False):
        if frame in ("wind", "stability"):
            if not moment:
                v = ca.vertcat(-v[0], v[1], -v[2])
            return wind_to_body(alpha, 0.0 if frame == "stability" else beta) @ v
        if frame == "axial" and not moment:
            return ca.vertcat(-v[0], v[1], -v[2])
        return v


def wind_to_body(alpha, beta) -> ca.SX:
    """The wind → body rotation ``T_wb`` (JSBSim's ``Tw2b``).

    Parameters
    ----------
    alpha, beta : casadi.SX or float
        Angle of attack and sideslip [rad].
    """
    ca_, sa, cb, sb = ca.cos(alpha), ca.sin(alpha), ca.cos(beta), ca.sin(beta)
    return ca.vertcat(ca.horzcat(ca_ * cb, -ca_ * sb, -sa), ca.horzcat(sb, cb, 0.0),
                      ca.horzcat(sa * cb, -sa * sb, ca_))


def _frame(axis: Node, kind: str) -> str:
    name, frame = axis.attrib.get("name", ""), axis.attrib.get("frame", "").upper()
    if frame not in ("", "BODY", "STABILITY", "WIND"):
        raise axis.error(f"frame={frame!r}: use BODY, STABILITY or WIND")
    if kind == "moment":
        return {"": "body", "BODY": "body", "STABILITY": "stability", "WIND": "wind"}[frame]
    if name in ("LIFT", "DRAG"):
        return "wind"
    if name in ("AXIAL", "NORMAL"):
        return "axial"
    if name == "SIDE":
        return ""                                  # wind or axial: decided by the others
    return {"": "body", "BODY": "body", "STABILITY": "stability", "WIND": "wind"}[frame]


def read_aerodynamics(node: Node) -> Aerodynamics:
    """The :class:`Aerodynamics` of an ``<aerodynamics>`` element.

    Parameters
    ----------
    node : Node
        The ``<aerodynamics>`` element.

    Raises
    ------
    JSBSimError
        On an unknown axis, mixed axis systems, or an element the importer cannot read.
    """
    from .units import to_unit

    functions, declared, axes = {}, {}, []
    frames = {"force": set(), "moment": set()}
    shift = None
    alpha_limits = None
    for child in node.elements():
        if child.tag == "function":
            functions[_name(child)] = child
        elif child.tag == "property":
            declared[child.text.strip()] = (float(child.attrib.get("value", 0.0)), child)
        elif child.tag == "axis":
            name = child.attrib.get("name", "").upper()
            if name not in _INDEX:
                raise child.error(f"unknown axis {name!r}: use DRAG SIDE LIFT, X Y Z, AXIAL SIDE NORMAL "
                                  f"or ROLL PITCH YAW")
            kind = "moment" if _INDEX[name] >= 3 else "force"
            frames[kind].add(_frame(child, kind))
            for f in child.elements():
                if f.tag != "function":
                    raise f.error("an <axis> holds <function> elements only")
                if "name" in f.attrib:
                    functions[f.attrib["name"]] = f
                axes.append((_INDEX[name], f, f.attrib.get("apply_at_cg", "false") == "true"))
        elif child.tag == "aero_ref_pt_shift_x":
            shift = child.find("function")
            if shift is None:
                raise child.error("aero_ref_pt_shift_x needs a <function>")
        elif child.tag == "alphalimits":
            unit = child.attrib.get("unit", "RAD")
            alpha_limits = tuple(to_unit(Node(c.tag, {"unit": unit}, c.file, c.line, c.text), "RAD")
                                 for c in (child.find("min"), child.find("max")) if c is not None)
        elif child.tag == "hysteresis_limits":
            pass                # the hysteresis state is the parameter stall_hyst_norm
        else:
            raise child.error(f"<{child.tag}> inside <aerodynamics> is not supported by the importer")
    force = frames["force"] - {""}
    if len(force) > 1 or len(frames["moment"]) > 1:
        raise node.error(f"mixed aerodynamic axis systems ({', '.join(sorted(force | frames['moment']))}): "
                         f"use one force system and one moment frame")
    return Aerodynamics(axes=tuple(axes), force_frame=(force or {"wind"}).pop(),
                        moment_frame=(frames["moment"] or {"body"}).pop(), functions=functions,
                        declared=declared, shift=shift,
                        alpha_limits=alpha_limits if alpha_limits and len(alpha_limits) == 2 else None)


def _name(node: Node) -> str:
    name = node.attrib.get("name")
    if not name:
        raise node.error("a function outside an axis needs a name (the property it defines)")
    return name
