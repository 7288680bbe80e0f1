"""The console's AIRCRAFT argument: a data file, a built-in name, or an aircraft from JSBSim.

``AIRCRAFT`` is one of

* a built-in name (``navion``) or the path of a JSON aircraft data file
  (:func:`aerotraj.aero.aircraft_data.load_aircraft`);
* ``jsbsim:NAME``, an aircraft of the installed ``jsbsim`` package (``jsbsim:c172p``),
  the path of a JSBSim aircraft XML file, or the folder holding ``NAME/NAME.xml``
  (:func:`aerotraj.models.aircraft.aircraft_model` imports it).

:func:`load_aircraft_argument` returns ``(data, model)``: ``data`` is what the apps read
about the airplane (``name``, ``units``, the reference speed ``V`` and altitude ``h``,
None when the source has none, as a JSBSim aircraft), ``model`` the 12-state Euler model.
Every way the argument can be wrong is a :class:`~aerotraj.apps._common.UsageError`
naming it, or the importer's :class:`~aerotraj.aero.jsbsim.JSBSimError` (a ``ValueError``:
exit status 2): a missing file, a file that is not an aircraft, ``jsbsim:`` without the
jsbsim package (the message gives the install command).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from ..aero.aircraft_data import AircraftDataError, load_aircraft
from ..aero.jsbsim import is_jsbsim_source
from ..models.aircraft import aircraft_model
from ._common import UsageError

__all__ = ["AIRCRAFT_HELP", "ImportedAircraft", "load_aircraft_argument"]

#: The help text of the AIRCRAFT argument.
AIRCRAFT_HELP = ("aircraft: a built-in name (navion), a JSON data file, or from JSBSim: jsbsim:NAME (e.g. "
                 "jsbsim:c172p), a JSBSim aircraft .xml file or its folder")


@dataclass(frozen=True)
class ImportedAircraft:
    """What the apps read about an aircraft imported from JSBSim XML.

    Parameters
    ----------
    name : str
        The aircraft's name (the XML's ``name`` attribute, or the argument).
    units : str
        ``"english"``: JSBSim aircraft are imported in ft, lbf, slug.
    V, h : float or None
        Reference speed [ft/s] and altitude [ft]: None (JSBSim files have none; the
        apps ask for ``--speed``).
    """

    name: str
    units: str = "english"
    V: float | None = None
    h: float | None = None


def load_aircraft_argument(text: str, *, density: str = "constant"):
    """``(data, model)`` for the AIRCRAFT argument, or a one-line :class:`UsageError`.

    Parameters
    ----------
    text : str
        The AIRCRAFT argument (see the module docstring).
    density : {"constant", "atmosphere"}
        Density of a data-file model (an imported JSBSim model always takes the
        atmosphere at its altitude: its aerodynamics read the Mach number).

    Returns
    -------
    tuple
        ``(data, model)``: the data file (:class:`~aerotraj.aero.aircraft_data.AircraftData`)
        or :class:`ImportedAircraft`, and the Euler model.
    """
    if is_jsbsim_source(text):
        return _imported(text)
    try:
        data = load_aircraft(text)
    except FileNotFoundError as err:
        raise UsageError(f"AIRCRAFT {text!r}: {err}; or give jsbsim:NAME for an aircraft of JSBSim") from None
    except UnicodeDecodeError as err:
        raise UsageError(f"AIRCRAFT {text!r}: not UTF-8 text (byte {err.start}: {err.reason}); give "
                         f"a JSON aircraft data file") from None
    return data, aircraft_model(data, density=density)


def _imported(text: str):
    if not text.startswith("jsbsim:") and not Path(text).exists():
        raise UsageError(f"AIRCRAFT {text!r}: no such file or folder; give a JSBSim aircraft .xml file, its "
                         f"folder, or jsbsim:NAME")
    try:
        model = aircraft_model(text, density="atmosphere")
    except (FileNotFoundError, AircraftDataError) as err:
        raise UsageError(f"AIRCRAFT {text!r}: {err}") from None
    except UnicodeDecodeError as err:
        raise UsageError(f"AIRCRAFT {text!r}: not UTF-8 text (byte {err.start}: {err.reason}); give a JSBSim "
                         f"aircraft XML file") from None
    return ImportedAircraft(name=model.jsbsim.name), model
