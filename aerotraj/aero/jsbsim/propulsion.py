"""``<propulsion>``: where each engine's thrust acts, and a propeller's induced velocity.

By default the thrust is the control ``T`` [lbf], the total of all engines, shared equally; each
engine's share acts along its thruster's axis at the thruster's location (the moment
about the CG included). A thruster oriented by ``pitch`` θ and ``yaw`` ψ pushes along
``(cos θ cos ψ, cos θ sin ψ, −sin θ)`` in body axes (JSBSim's FGForce). A propeller's
induced velocity follows from its thrust by momentum theory,

    v_i = ½ (−V_a + √(V_a² + 2 T_e/(ρ A)))

(A = π D²/4 the disc, V_a the air speed along the shaft at the propeller), JSBSim's
``propulsion/engine[i]/prop-induced-velocity_fps`` that the propeller wash on the tail
(``qbar-induced-psf``) reads. A turbine engine can instead give its settled thrust from
its tables at a throttle (:class:`Turbine`). Engine dynamics (spool-up), piston engines'
power tables, propeller torque and P-factor are not modelled: their thrust is the control.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import casadi as ca
import numpy as np

from .mass import location
from .units import to_unit
from .xml import Node, parse

__all__ = ["Engine", "Turbine", "read_propulsion"]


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
    turbine : Turbine or None
        A turbine engine's thrust tables.
    """

    kind: str
    thruster: str
    location: np.ndarray
    direction: np.ndarray
    diameter: float | None
    turbine: Turbine | None = None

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


@dataclass(frozen=True)
class Turbine:
    """A turbine engine's steady thrust (JSBSim's FGTurbine with the spools settled).

    At throttle δ the high-pressure spool settles at ``N2 = idle + δ (max − idle)``, so
    ``T = T_idle + (T_mil0 − T_idle) f_mil(M, h_ρ) δ²`` with ``T_idle = T_mil0 f_idle(M, h_ρ)``
    (``T_mil0`` the ``<milthrust>``, ``f_idle``, ``f_mil`` the ``IdleThrust`` and
    ``MilThrust`` tables over Mach and density altitude), less the ``<bleed>`` fraction,
    and the fuel flow is ``T × tsfc`` [lbm/h] (JSBSim also corrects the tsfc for
    temperature and spool speed; that correction is not reproduced). Afterburning
    (``AugThrust``) and water injection are not modelled: δ stays within [0, 1].

    Attributes
    ----------
    milthrust : float
        Sea-level static military thrust [lbf].
    idle, mil : Node
        The ``IdleThrust`` and ``MilThrust`` functions.
    tsfc : float
        Thrust-specific fuel consumption [lbm/(lbf h)].
    bleed : float
        Fraction of the thrust taken by bleed air.
    """

    milthrust: float
    idle: Node
    mil: Node
    tsfc: float
    bleed: float = 0.0

    def thrust(self, throttle, build):
        """Steady thrust [lbf] at ``throttle`` (0 idle … 1 military).

        Parameters
        ----------
        throttle : casadi.SX
            Throttle position δ.
        build : callable
            ``build(node) -> SX`` of a function element.
        """
        idle = self.milthrust * build(self.idle)
        return (idle + (self.milthrust - idle) * build(self.mil) * throttle**2) * (1.0 - self.bleed)


def _turbine(doc: Node) -> Turbine:
    functions = {f.attrib.get("name"): f for f in doc.findall("function")}
    missing = [n for n in ("IdleThrust", "MilThrust") if n not in functions]
    if missing or doc.find("milthrust") is None:
        raise doc.error(f"a turbine engine needs <milthrust> and the functions IdleThrust and MilThrust "
                        f"(missing: {', '.join(missing) or 'milthrust'})")
    tsfc, bleed = doc.find("tsfc"), doc.find("bleed")
    return Turbine(milthrust=doc.find("milthrust").number(), idle=functions["IdleThrust"],
                   mil=functions["MilThrust"], tsfc=0.0 if tsfc is None else tsfc.number(),
                   bleed=0.0 if bleed is None else bleed.number())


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
        doc = parse(_file(eng.attrib["file"], engine_folders, eng)) if "file" in eng.attrib else eng
        kind = doc.tag
        thr = eng.find("thruster")
        if thr is None:
            raise eng.error("an engine needs a <thruster>")
        loc = thr.find("location")
        if loc is None:
            raise thr.error("a thruster needs a <location>")
        thruster, diameter = "direct", None
        if "file" in thr.attrib:
            thr_doc = parse(_file(thr.attrib["file"], engine_folders, thr))
            thruster = thr_doc.tag
            if thr_doc.find("diameter") is not None:
                diameter = to_unit(thr_doc.find("diameter"), "FT")
        engines.append(Engine(kind=kind, thruster=thruster, location=location(loc),
                              direction=_direction(thr.find("orient")), diameter=diameter,
                              turbine=_turbine(doc) if kind == "turbine_engine" else None))
    return engines, node.findall("tank")
