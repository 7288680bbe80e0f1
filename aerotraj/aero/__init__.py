"""Force-and-moment models: the interface (FlightState, ForceModel), the projectile of 7.3.33,
aircraft data files and their stability-derivative model."""
