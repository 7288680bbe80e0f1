"""``<propulsion>``: where each engine's thrust acts, and a propeller's induced velocity.

The thrust is the control ``T`` [lbf], the total of all engines, shared equally; each
engine's share acts along its thruster's axis at the thruster's location (the moment
about the CG included). A thruster oriented by ``pitch`` θ and ``yaw`` ψ pushes along
``(cos θ cos ψ, cos θ sin ψ, −sin θ)`` in body axes (JSBSim's FGForce). A propeller's
induced velocity follows from its thrust by momentum theory,

    v_i = ½ (−V_a + √(V_a² + 2 T_e/(ρ A)))

(A = π D²/4 the disc, V_a the air speed along the shaft at the propeller), JSBSim's
``propulsion/engine[i]/prop-induced-velocity_fps`` that the propeller wash on the tail
(``qbar-induced-psf``) reads. Engine dynamics, the engines' own thrust and power tables,
propeller torque and P-factor are not modelled: the thrust is the control.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import casadi as ca
import numpy as np

from .mass import location
from .units import to_unit
from .xml import Node, parse

__all__ = ["Engine", "read_propulsion"]


@dataclass(frozen=True)
class Engine:
    """One engine and its thruster.

    Attributes
    ----------
    kind : str
        The engine file's root element (``piston_engine``, ``turbine_engine``, ...).
    thruster : str
        The thruster file's root element (``propeller``, ``nozzle``, ``direct``, ...).
    location : numpy.ndarray
        Thruster location, structural frame [in].
    direction : numpy.ndarray
        Unit thrust direction in body axes.
    diameter : float or None
        Propeller diameter [ft].
    """

    kind: str
    thruster: str
    location: np.ndarray
    direction: np.ndarray
    diameter: float | None

    def induced_velocity(self, T_e, rho, V_a):
        """Momentum-theory induced velocity [ft/s] at thrust ``T_e`` [lbf].

        Parameters
        ----------
        T_e : casadi.SX
            This engine's thrust [lbf].
        rho : casadi.SX
            Density [slug/ft³].
        V_a : casadi.SX
            Air speed along the shaft at the propeller [ft/s].
        """
        area = 0.25 * np.pi * self.diameter**2
        total = V_a * ca.fabs(V_a) + 2.0 * T_e / (rho * area)
        return 0.5 * (-V_a + ca.sign(total) * ca.sqrt(ca.fabs(total)))


def _file(name: str, folders: list[Path], node: Node) -> Path:
    for folder in folders:
        for candidate in (folder / name, folder / f"{name}.xml"):
            if candidate.is_file():
                return candidate
    raise node.error(f"file {name!r} not found in {', '.join(map(str, folders))}")


def _direction(orient: Node | None) -> np.ndarray:
    if orient is None:
        return np.array([1.0, 0.0, 0.0])
    unit = orient.attrib.get("unit", "RAD")
    angles = {}
    for tag in ("pitch", "yaw"):
        child = orient.find(tag)
        angles[tag] = 0.0 if child is None else to_unit(Node(tag, {"unit": unit}, child.file, child.line,
                                                              child.text), "RAD")
    th, ps = angles["pitch"], angles["yaw"]
    return np.array([np.cos(th) * np.cos(ps), np.cos(th) * np.sin(ps), -np.sin(th)])


def read_propulsion(node: Node | None, engine_folders: list[Path]) -> tuple[list[Engine], list[Node]]:
    """The engines and the tanks of a ``<propulsion>`` element.

    Parameters
    ----------
    node : Node or None
        The ``<propulsion>`` element (None: no engines, no tanks).
    engine_folders : list of pathlib.Path
        Where engine and thruster files are looked for, in order.

    Raises
    ------
    JSBSimError
        On a missing engine or thruster file or location.
    """
    if node is None:
        return [], []
    engines = []
    for eng in node.findall("engine"):
        kind = parse(_file(eng.attrib["file"], engine_folders, eng)).tag if "file" in eng.attrib else eng.tag
        thr = eng.find("thruster")
        if thr is None:
            raise eng.error("an engine needs a <thruster>")
        loc = thr.find("location")
        if loc is None:
            raise thr.error("a thruster needs a <location>")
        thruster, diameter = "direct", None
        if "file" in thr.attrib:
            doc = parse(_file(thr.attrib["file"], engine_folders, thr))
            thruster = doc.tag
            if doc.find("diameter") is not None:
                diameter = to_unit(doc.find("diameter"), "FT")
        engines.append(Engine(kind=kind, thruster=thruster, location=location(loc),
                              direction=_direction(thr.find("orient")), diameter=diameter))
    return engines, node.findall("tank")
