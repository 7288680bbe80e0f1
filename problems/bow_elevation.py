"""The main job: bow elevation that puts the Example 7.3.4 arrow on a target 100 yd away."""
from aerotraj.apps.bow_elevation import main
raise SystemExit(main())
