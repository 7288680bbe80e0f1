"""Example 7.3.4 (Phillips, Mechanics of Flight): the arrow 100 yd downrange, table and the book's four plots."""
from aerotraj.apps.arrow import main
raise SystemExit(main())
