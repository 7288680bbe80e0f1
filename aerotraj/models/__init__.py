"""Assembled flight models: rigid body with Euler angles (12 states) or a quaternion
(13 states), the longitudinal plane (6 states), the projectile of Example 7.3.3, and the
aircraft of a stability-derivative data file; the projectile in six degrees of freedom
with a wind vector, constant or varying with height; the point-mass flight-path model of
aircraft performance and Bryson's interceptor on it."""

from .aircraft import AircraftModel, aircraft_model
from .euler import euler_model
from .flight import ConstantMass, VariableMass
from .longitudinal import longitudinal_model
from .interceptor import interceptor_model
from .point_mass import PointMassModel, point_mass_model
from .projectile import ARROW_7_3_4, ProjectileCase, projectile_model
from .projectile6dof import launch_state_6dof, projectile6dof_model
from .quaternion import quaternion_model
from .wind import Wind

__all__ = ["euler_model", "quaternion_model", "longitudinal_model", "projectile_model",
           "ProjectileCase", "ARROW_7_3_4", "ConstantMass", "VariableMass", "aircraft_model",
           "AircraftModel", "projectile6dof_model", "launch_state_6dof", "Wind", "point_mass_model",
           "PointMassModel", "interceptor_model"]
