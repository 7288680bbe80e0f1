"""Launch angle for the maximum range of the Example 7.3.4 arrow over level ground."""
from aerotraj.apps.max_range import main
raise SystemExit(main())
