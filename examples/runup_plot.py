"""Worked example: a 0 to 100,000 RPM run-up of the thesis rotor, plotted with frbfast.plots into
axes of one's own.

    python examples/runup_plot.py [OUT_DIR]

writes the run's store and ``runup_example.png`` into OUT_DIR (default ``runs/example``).
"""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # a script without a display (frbfast itself never sets the backend)
import matplotlib.pyplot as plt  # noqa: E402

import frbfast.runup as ru  # noqa: E402
from frbfast import plots  # noqa: E402
from frbfast.cases import load_case  # noqa: E402

out = Path(sys.argv[1] if len(sys.argv) > 1 else "runs/example")
out.mkdir(parents=True, exist_ok=True)
case = load_case("point_mass")
r = ru.runup(case, t_end=4.0, out=out / "run.zarr", progress=True)
fig, ax = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
plots.eccentricity(r, ax=ax[0])
plots.ring_speed_ratio(r, ax=ax[1])
plots.peak_pressure(r, ax=ax[2])
fig.suptitle(
    f"frbfast run-up of '{case.name}' (thesis wedge, cavitation margin 1 atm, tables): {r.stats['accepted']:,} steps", fontsize=10
)
fig.tight_layout()
fig.savefig(out / "runup_example.png", dpi=110)
print(f"wrote {out / 'runup_example.png'} ({r.meta['wall_time_s']:.1f} s of integration)")
