#!/usr/bin/env bash
# `pip install .` as a new user with a current Python stack would run it (issue #26): a virtual
# environment of Debian's python3 made with --system-site-packages, NumPy 2 and pandas 3 from
# PyPI installed in it first, then the package built from this tree (scikit-build-core and
# pybind11 >= 2.12 from PyPI in pip's isolated build environment). Checks that pip kept NumPy 2
# and pandas 3, that the module imports and runs with them (a run, Result.to_pandas(), the core
# functions), then runs the package's own tests of the installed copy that need only NumPy and
# pandas (and the MCAP test, with the mcap package). No pip cache is used or assumed.
# Usage: scripts/check-pip-numpy2.sh [WORKDIR]   (default: a fresh temporary directory)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
work="${1:-$(mktemp -d)}"
python=/usr/bin/python3
start=$(date +%s)
"$python" -m venv --system-site-packages "$work/venv"
pip=("$work/venv/bin/python" -m pip --no-cache-dir --disable-pip-version-check)
"${pip[@]}" install -q "numpy>=2" "pandas>=3" mcap
"${pip[@]}" install -q "$root"
versions=$("$work/venv/bin/python" -c 'import numpy, pandas; print(numpy.__version__, pandas.__version__)')
echo "check-pip-numpy2: NumPy and pandas after pip install .: $versions"
read -r np pd <<<"$versions"
if [ "${np%%.*}" -lt 2 ] || [ "${pd%%.*}" -lt 3 ]; then
  echo "check-pip-numpy2: pip replaced NumPy 2 or pandas 3 (now $versions)" >&2
  exit 1
fi
# the installed package, not the source tree: run from the scratch directory without PYTHONPATH
cd "$work"
env -u PYTHONPATH "$work/venv/bin/python" - "$root" <<'PY'
import sys
from pathlib import Path

import numpy as np
import ricimaf

root = Path(sys.argv[1])
assert Path(ricimaf.__file__).is_relative_to(Path(sys.prefix)), ricimaf.__file__
r = ricimaf.simulate(str(root / "data/params.yaml"), str(root / "examples/scenarios/turn.yaml"), integrator="rk")
df = r.to_pandas()
assert len(df) == len(r) == 501 and np.array_equal(df["x"].to_numpy(), r["x"])
M = ricimaf.mass_matrix(ricimaf.Params(), np.zeros((3, 7)))
assert M.shape == (3, 7, 7) and M.dtype == np.float64
print(f"check-pip-numpy2: ricimaf {ricimaf.__version__} from {Path(ricimaf.__file__).parent}: "
      f"simulate, to_pandas ({len(df)} rows) and mass_matrix run with NumPy {np.__version__}")
PY
# the package's tests that need only it, NumPy, pandas and mcap, on the installed copy (pytest puts
# python/tests on sys.path, not python/: `import ricimaf` finds the venv's; the header names it)
env -u PYTHONPATH PYTHONDONTWRITEBYTECODE=1 "$work/venv/bin/python" -m pytest -q -p no:cacheprovider \
  "$root/python/tests/test_runs.py" "$root/python/tests/test_functions.py" "$root/python/tests/test_export.py" \
  "$root/python/tests/test_mcap.py"
echo "check-pip-numpy2: done in $(($(date +%s) - start)) s"
