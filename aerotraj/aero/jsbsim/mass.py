"""``<metrics>`` and ``<mass_balance>``: reference geometry, weight, CG and inertia.

JSBSim places everything in its structural frame (x aft, y right, z up, inches). The
body axes (x forward, y right, z down, feet, origin at the CG) are reached by
``r_b = ((x_cg − x)/12, (y − y_cg)/12, (z_cg − z)/12)``. The weight is the empty weight
plus the point masses plus the fuel in the tanks at their declared contents; the CG
their weighted mean; the inertia the empty aircraft's (given about its own CG) moved to
the total CG by the parallel-axis theorem, plus each point mass and tank as a point
(and a point mass's own shape inertia where its ``<form>`` gives one). The products of
inertia are Phillips's (7.2.20: ``Ixz = ∫ x z dm`` appears as ``−Ixz`` in the tensor);
JSBSim's file entries ``<ixz>``, ``<ixy>``, ``<iyz>`` hold the tensor's off-diagonal
entries with JSBSim's sign convention (``ixz`` is the tensor entry, ``ixy``/``iyz`` its
negatives), and are read as JSBSim reads them.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from .units import INCH, SLUG_PER_LB, to_unit
from .xml import Node

__all__ = ["MassBalance", "Metrics", "location", "read_mass_balance", "read_metrics"]


def location(node: Node) -> np.ndarray:
    """A ``<location>`` (x, y, z children, ``unit`` attribute) in structural inches.

    Parameters
    ----------
    node : Node
        The ``<location>`` (or ``<orient>``-like triplet) element.
    """
    unit = node.attrib.get("unit", "IN")
    out = []
    for axis in "xyz":
        child = node.find(axis)
        if child is None:
            out.append(0.0)
            continue
        out.append(to_unit(Node(child.tag, {"unit": unit}, child.file, child.line, child.text), "IN"))
    return np.array(out)


@dataclass(frozen=True)
class Metrics:
    """Reference geometry.

    Attributes
    ----------
    S, b, cbar : float
        Wing area [ft²], span [ft], mean aerodynamic chord [ft].
    iw : float
        Wing incidence [rad].
    Sh, lh, Sv, lv : float
        Horizontal and vertical tail areas [ft²] and arms [ft] (0 if absent).
    aero_rp : numpy.ndarray
        Aerodynamic reference point, structural frame [in].
    """

    S: float
    b: float
    cbar: float
    iw: float
    Sh: float
    lh: float
    Sv: float
    lv: float
    aero_rp: np.ndarray


def read_metrics(node: Node) -> Metrics:
    """The :class:`Metrics` of a ``<metrics>`` element.

    Parameters
    ----------
    node : Node
        The ``<metrics>`` element.
    """
    def get(tag, target, required=False, default=0.0):
        child = node.find(tag)
        if child is None:
            if required:
                raise node.error(f"<metrics> needs <{tag}>")
            return default
        return to_unit(child, target)

    rp = next((loc for loc in node.findall("location") if loc.attrib.get("name") == "AERORP"), None)
    if rp is None:
        raise node.error("<metrics> needs <location name=\"AERORP\"> (the aerodynamic reference point)")
    return Metrics(S=get("wingarea", "FT2", True), b=get("wingspan", "FT", True), cbar=get("chord", "FT", True),
                   iw=get("wing_incidence", "RAD"),
                   Sh=get("htailarea", "FT2"), lh=get("htailarm", "FT"), Sv=get("vtailarea", "FT2"),
                   lv=get("vtailarm", "FT"), aero_rp=location(rp))


@dataclass(frozen=True)
class MassBalance:
    """Weight, CG and inertia of the loaded aircraft.

    Attributes
    ----------
    W : float
        Weight [lbf].
    cg : numpy.ndarray
        CG, structural frame [in].
    J : numpy.ndarray
        Inertia tensor about the CG in body axes [slug·ft²] (off-diagonals ``−Ixy`` ...).
    masses : dict
        The point masses and tanks by name: weight [lbf].
    """

    W: float
    cg: np.ndarray
    J: np.ndarray
    masses: Mapping[str, float]

    def to_body(self, r) -> np.ndarray:
        """A structural-frame point [in] in body axes about the CG [ft].

        Parameters
        ----------
        r : array_like
            (x, y, z) in the structural frame [in].
        """
        r = np.asarray(r, dtype=float)
        return INCH * np.array([self.cg[0] - r[0], r[1] - self.cg[1], self.cg[2] - r[2]])

    @property
    def inertia(self) -> dict[str, float]:
        """Ixx Iyy Izz Ixy Ixz Iyz with Phillips's signs (7.2.20) [slug·ft²]."""
        J = self.J
        return {"Ixx": J[0, 0], "Iyy": J[1, 1], "Izz": J[2, 2], "Ixy": -J[0, 1], "Ixz": -J[0, 2], "Iyz": -J[1, 2]}


def _point_inertia(mass: float, r_b: np.ndarray) -> np.ndarray:
    """Inertia tensor of a point mass [slug] at ``r_b`` [ft] about the origin."""
    return mass * (float(r_b @ r_b) * np.eye(3) - np.outer(r_b, r_b))


def _shape_inertia(node: Node, mass: float) -> np.ndarray:
    """A point mass's own inertia from its ``<form shape=...>`` (tube, cylinder, sphere, ball)."""
    form = node.find("form")
    if form is None:
        return np.zeros((3, 3))
    radius = to_unit(form.find("radius"), "FT") if form.find("radius") is not None else 0.0
    length = to_unit(form.find("length"), "FT") if form.find("length") is not None else 0.0
    shape = form.attrib.get("shape", "")
    if shape == "tube":          # thin-walled tube along x
        return np.diag([mass * radius**2, *(2 * [mass * (6 * radius**2 + length**2) / 12])])
    if shape == "cylinder":      # solid cylinder along x
        return np.diag([mass * radius**2 / 2, *(2 * [mass * (3 * radius**2 + length**2) / 12])])
    if shape == "sphere":        # thin spherical shell
        return np.eye(3) * (2 * mass * radius**2 / 3)
    if shape == "ball":          # solid sphere
        return np.eye(3) * (2 * mass * radius**2 / 5)
    raise form.error(f"point-mass shape {shape!r} is unknown: use tube, cylinder, sphere or ball")


def _find_location(node: Node, what: str) -> np.ndarray:
    loc = node.find("location")
    if loc is None:
        raise node.error(f"{what} has no <location>")
    return location(loc)


def read_mass_balance(node: Node, tanks: list[Node], overrides: Mapping[str, float] | None = None) -> MassBalance:
    """The :class:`MassBalance` of ``<mass_balance>`` with the fuel tanks.

    Parameters
    ----------
    node : Node
        The ``<mass_balance>`` element.
    tanks : list of Node
        The ``<tank>`` elements of ``<propulsion>`` (their ``<contents>`` count).
    overrides : dict, optional
        Weights [lbf] by point-mass or tank name (unnamed tanks are ``tank0``, ``tank1``,
        ... in file order), replacing the file's.

    Raises
    ------
    JSBSimError
        On a missing entry, or an override naming no point mass or tank.
    """
    overrides = dict(overrides or {})
    J0 = np.zeros((3, 3))
    entries = {}
    for tag in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz"):
        child = node.find(tag)
        entries[tag] = 0.0 if child is None else to_unit(child, "SLUG*FT2")
    J0[:] = [[entries["ixx"], -entries["ixy"], entries["ixz"]],
             [-entries["ixy"], entries["iyy"], -entries["iyz"]],
             [entries["ixz"], -entries["iyz"], entries["izz"]]]
    empty = node.find("emptywt")
    W_empty = 0.0 if empty is None else to_unit(empty, "LBS")      # JSBSim's default
    cg_empty = next((location(loc) for loc in node.findall("location") if loc.attrib.get("name") == "CG"),
                    np.zeros(3))                                  # JSBSim's default
    points = []                                   # (name, weight, location, own inertia node)
    for pm in node.findall("pointmass"):
        weight = pm.find("weight")
        if weight is None:
            raise pm.error("a point mass needs <weight>")
        points.append((pm.attrib.get("name", f"pointmass{len(points)}"), to_unit(weight, "LBS"),
                       _find_location(pm, "a point mass"), pm))
    for i, tank in enumerate(tanks):
        contents = tank.find("contents")
        points.append((tank.attrib.get("name", f"tank{i}"),
                       0.0 if contents is None else to_unit(contents, "LBS"),
                       _find_location(tank, "a tank"), None))
    names = [p[0] for p in points]
    unknown = sorted(set(overrides) - set(names))
    if unknown:
        raise node.error(f"no point mass or tank named {', '.join(map(repr, unknown))}; "
                         f"the names are {', '.join(map(repr, names)) or 'none'}")
    points = [(n, float(overrides.get(n, w)), r, el) for n, w, r, el in points]
    W = W_empty + sum(p[1] for p in points)
    cg = (W_empty * cg_empty + sum((p[1] * p[2] for p in points), np.zeros(3))) / W
    balance = MassBalance(W=W, cg=cg, J=np.zeros((3, 3)), masses={p[0]: p[1] for p in points})
    J = J0 + _point_inertia(SLUG_PER_LB * W_empty, balance.to_body(cg_empty))
    for _, weight, r, el in points:
        mass = SLUG_PER_LB * weight
        J = J + _point_inertia(mass, balance.to_body(r))
        if el is not None:
            J = J + _shape_inertia(el, mass)
    return MassBalance(W=W, cg=cg, J=J, masses=balance.masses)
