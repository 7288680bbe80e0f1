"""Finding and reading a JSBSim aircraft: ``jsbsim:NAME``, a folder or an XML file.

:func:`load_jsbsim` reads the file's ``<metrics>``, ``<mass_balance>``,
``<propulsion>`` and ``<aerodynamics>`` (following ``file="..."`` references) into a
:class:`JSBSimAircraft`; the force model is
:class:`~aerotraj.aero.jsbsim.forces.JSBSimForces`.
"""

from __future__ import annotations

import importlib.util
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from .aerodynamics import Aerodynamics, read_aerodynamics
from .mass import MassBalance, Metrics, read_mass_balance, read_metrics
from .propulsion import Engine, read_propulsion
from .xml import JSBSimError, Node, parse

__all__ = ["JSBSimAircraft", "is_jsbsim_source", "jsbsim_root", "load_jsbsim", "shipped_aircraft"]

#: How to get the jsbsim package.
INSTALL = "pip install 'aerotraj[jsbsim]'"


@dataclass(frozen=True)
class JSBSimAircraft:
    """A JSBSim aircraft as read from its files.

    Attributes
    ----------
    name : str
        The aircraft's name (``<fdm_config name=...>``).
    path : pathlib.Path
        Its main XML file.
    metrics : Metrics
        Reference geometry.
    mass : MassBalance
        Weight, CG and inertia as loaded.
    engines : tuple of Engine
        Engines and thrusters.
    aero : Aerodynamics
        The aerodynamics.
    """

    name: str
    path: Path
    metrics: Metrics
    mass: MassBalance
    engines: tuple[Engine, ...]
    aero: Aerodynamics


def jsbsim_root() -> Path:
    """The installed jsbsim package's data folder (``aircraft/``, ``engine/``).

    Raises
    ------
    JSBSimError
        If the jsbsim package is not installed (the message gives the install command).
    """
    spec = importlib.util.find_spec("jsbsim")
    if spec is None or spec.origin is None:
        raise JSBSimError("jsbsim:", "", f"the jsbsim package is not installed: {INSTALL}")
    return Path(spec.origin).parent


def shipped_aircraft() -> list[str]:
    """Names of the aircraft shipped with the installed jsbsim package (``jsbsim:NAME``)."""
    folder = jsbsim_root() / "aircraft"
    return sorted(p.name for p in folder.iterdir() if (p / f"{p.name}.xml").is_file())


def is_jsbsim_source(source) -> bool:
    """Whether ``source`` names a JSBSim aircraft: ``jsbsim:NAME``, an ``.xml`` file or a folder.

    Parameters
    ----------
    source : object
        What :func:`~aerotraj.models.aircraft.aircraft_model` was given.
    """
    if not isinstance(source, (str, Path)):
        return False
    text = str(source)
    return text.startswith("jsbsim:") or text.lower().endswith(".xml") or Path(text).is_dir()


def _main_file(source: str | Path) -> tuple[Path, list[Path]]:
    """The aircraft's XML file and the folders its engine files are looked for in."""
    text = str(source)
    if text.startswith("jsbsim:"):
        root = jsbsim_root()
        name = text[len("jsbsim:"):]
        path = root / "aircraft" / name / f"{name}.xml"
        if not name or not path.is_file():
            raise JSBSimError(text, "", f"no aircraft {name!r} in the jsbsim package; shipped: "
                                        f"{', '.join(shipped_aircraft())}")
        return path, [path.parent / "Engines", root / "engine"]
    path = Path(source)
    if path.is_dir():
        if not (path / f"{path.name}.xml").is_file():
            raise JSBSimError(text, "", f"the folder holds no {path.name}.xml: give a JSBSim aircraft XML "
                                        f"file, its folder (NAME/NAME.xml), or 'jsbsim:NAME'")
        path = path / f"{path.name}.xml"
    if not path.is_file():
        raise JSBSimError(text, "", "no such file: give a JSBSim aircraft XML file, its folder, or "
                                    "'jsbsim:NAME'")
    return path, [path.parent / "Engines", path.parent.parent.parent / "engine", path.parent]


def _section(root: Node, tag: str, folder: Path) -> Node | None:
    node = root.find(tag)
    if node is not None and "file" in node.attrib:
        name = node.attrib["file"]
        target = folder / name if (folder / name).is_file() else folder / f"{name}.xml"
        if not target.is_file():
            raise node.error(f"file {name!r} not found beside the aircraft ({folder})")
        node = parse(target)
    return node


def load_jsbsim(source: str | Path, masses: Mapping[str, float] | None = None) -> JSBSimAircraft:
    """Read a JSBSim aircraft.

    Parameters
    ----------
    source : str or pathlib.Path
        ``"jsbsim:NAME"`` (an aircraft of the installed jsbsim package), the path of the
        aircraft's XML file, or its folder (``NAME/NAME.xml``).
    masses : dict, optional
        Weights [lbf] of point masses and tanks by name, replacing the file's
        (unnamed tanks are ``tank0``, ``tank1``, ...).

    Raises
    ------
    JSBSimError
        (an :class:`~aerotraj.aero.aircraft_data.AircraftDataError`) on a missing file,
        a file that is not a JSBSim aircraft, or anything the importer cannot translate:
        the message names the element, the file and the line.
    """
    path, engine_folders = _main_file(source)
    root = parse(path)
    if root.tag != "fdm_config":
        raise root.error(f"not a JSBSim aircraft: the root element is <{root.tag}>, not <fdm_config>")
    missing = [t for t in ("metrics", "mass_balance", "aerodynamics") if root.find(t) is None]
    if missing:
        raise root.error(f"a JSBSim aircraft needs {', '.join(f'<{t}>' for t in missing)} "
                         f"(the importer reads metrics, mass_balance, propulsion and aerodynamics)")
    folder = path.parent
    engines, tanks = read_propulsion(_section(root, "propulsion", folder), engine_folders)
    return JSBSimAircraft(name=root.attrib.get("name", path.stem), path=path,
                          metrics=read_metrics(_section(root, "metrics", folder)),
                          mass=read_mass_balance(_section(root, "mass_balance", folder), tanks, masses),
                          engines=tuple(engines), aero=read_aerodynamics(_section(root, "aerodynamics", folder)))
