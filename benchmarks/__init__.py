"""frbfast benchmarks: ``python -m benchmarks`` (see __main__.py)."""

import os
import sys

# Run from the repository root, ``python -m benchmarks`` would import the source tree's frbfast,
# which lacks the installed layout (frbfast.builders and frbfast.tables come from builders/ and
# tables/ through package-dir). Put the root last, so the installed package is measured.
_ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path[:] = [p for p in sys.path if os.path.abspath(p or os.curdir) != _ROOT] + [_ROOT]
