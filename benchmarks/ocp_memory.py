"""Peak memory of a large collocation NLP (issue 18): 20,000 intervals of a double integrator.

The transcription is sparse: every per-mesh quantity (the NLP vector, its bounds, the
block index tables, the control-to-column weights) grows like ``N``, never ``N²``. The
problem — x'' = u, x(0) = 0, x(1) = 1 at rest at both ends, minimise ∫ u² (closed form
u* = 6 − 12 t, J* = 12) — is built and solved in a fresh child process for each size, with
Legendre degree 3 and quadratic controls (the default, the case whose control-to-column
map was a dense ``(3N) × (4N + 1)`` matrix: 2.4 GB at 5,000 intervals). Each line reports
the child's peak resident set (``ru_maxrss``), its build and solve times and the error of
J against 12; the target line says MET or NOT MET against 500 MB at 20,000 intervals.

Usage: ``python benchmarks/ocp_memory.py [--sizes N ...]`` (default 1000 5000 20000).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys

TARGET_MB, TARGET_N = 500.0, 20000

CHILD = r"""
import json, resource, sys, time
sys.path.insert(0, sys.argv[2])
from ocp_linear_solvers import double_integrator

N = int(sys.argv[1])
tic = time.perf_counter()
ocp = double_integrator(N)[0]
solver = ocp.build()
built = time.perf_counter()
sol = solver.solve()
done = time.perf_counter()
print(json.dumps({"N": N, "rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
                  "build_s": built - tic, "solve_s": done - built, "success": sol.success,
                  "error": abs(sol.objective - 12.0) / 12.0}))
"""


def measure(n: int) -> dict:
    """Build and solve at ``n`` intervals in a fresh process; its peak RSS and times."""
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                                                        os.environ.get("PYTHONPATH", "")])}
    out = subprocess.run([sys.executable, "-c", CHILD, str(n), os.path.dirname(os.path.abspath(__file__))],
                         capture_output=True, text=True, env=env, check=False)
    if out.returncode != 0:
        return {"N": n, "failed": out.stderr.strip().splitlines()[-1:] or ["(no message)"]}
    return json.loads(out.stdout.strip().splitlines()[-1])


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[1000, 5000, TARGET_N])
    args = parser.parse_args(argv)
    peak = None
    for n in args.sizes:
        r = measure(n)
        if "failed" in r:
            print(f"N = {n:6d}: failed: {r['failed'][0]}")
            continue
        print(f"N = {n:6d}: peak RSS {r['rss_mb']:7.1f} MB, build {r['build_s']:6.2f} s, solve {r['solve_s']:6.2f} s, "
              f"success {r['success']}, |J - 12|/12 = {r['error']:.1e}")
        if n == TARGET_N:
            peak = r["rss_mb"]
    if peak is None:
        print(f"target (<= {TARGET_MB:.0f} MB at {TARGET_N} intervals): NOT MEASURED")
    else:
        print(f"target (<= {TARGET_MB:.0f} MB at {TARGET_N} intervals): {'MET' if peak <= TARGET_MB else 'NOT MET'} "
              f"({peak:.1f} MB)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
