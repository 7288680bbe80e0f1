"""Modes of the Navion at its reference trim: table, eigenvalue plot and export of the linear model."""
from aerotraj.apps.linearize import modes_main as main
raise SystemExit(main())
