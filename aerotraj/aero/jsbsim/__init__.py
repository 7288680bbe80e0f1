"""JSBSim aircraft imported as force models.

``aircraft_model("jsbsim:c172p")`` (or the path of an aircraft's XML file or folder)
builds the same rigid-body model as any aircraft of this toolkit from JSBSim's data:
:mod:`.xml` reads the files (every element knows its file and line), :mod:`.units`
converts JSBSim's unit attributes, :mod:`.functions` and :mod:`.tables` translate the
function trees, :mod:`.properties` binds JSBSim's property names to the model's states,
controls and parameters, :mod:`.mass` reads metrics and mass balance, :mod:`.aerodynamics`
sums the axes into the force and moment at the CG, :mod:`.propulsion` places the thrust,
and :class:`.forces.JSBSimForces` is the force model.
"""

from .aircraft import (
           JSBSimAircraft,
           is_jsbsim_source,
           jsbsim_root,
           load_jsbsim,
           shipped_aircraft,
)
from .forces import JSBSimForces
from .xml import JSBSimError

__all__ = ["JSBSimAircraft", "JSBSimError", "JSBSimForces", "is_jsbsim_source", "jsbsim_root",
           "load_jsbsim", "shipped_aircraft"]
