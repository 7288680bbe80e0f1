"""Trim table of the Navion over its speed range: α, θ, δe and T against airspeed, plotted."""
from aerotraj.apps.trim import table_main as main
raise SystemExit(main())
