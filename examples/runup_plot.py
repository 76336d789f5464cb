"""Worked example: a 0 to 100,000 RPM run-up of the thesis rotor, plotted (docs/runup_example.png).

    python examples/runup_plot.py
"""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import frbfast.runup as ru  # noqa: E402
from frbfast.cases import load_case  # noqa: E402

case = load_case("point_mass")
r = ru.runup(case, t_end=4.0, dt=1e-5, out="runs/example", progress=True)
rpm = r.shaft_speed_rpm
step = 20
fig, ax = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
ax[0].plot(rpm[::step] / 1e3, r.eps_s_star[::step], lw=0.3, label="shaft in ring, eps_s*")
ax[0].plot(rpm[::step] / 1e3, r.eps_r[::step], lw=0.3, label="ring in housing, eps_r")
ax[0].set_ylabel("eccentricity ratio (-)")
ax[0].legend(loc="upper right", fontsize=8)
ax[1].plot(rpm[::step] / 1e3, r.ring_speed_ratio[::step], lw=0.8, color="k")
ax[1].set_ylabel("ring speed ratio w_r / w_s (-)")
ax[1].set_ylim(0, 0.5)
ax[2].plot(rpm[::step] / 1e3, r.film("inner", "peak_pressure_pa")[::step] / 1e5, lw=0.3, label="inner film")
ax[2].plot(rpm[::step] / 1e3, r.film("outer", "peak_pressure_pa")[::step] / 1e5, lw=0.3, label="outer film")
ax[2].set_ylabel("peak pressure (bar abs)")
ax[2].set_xlabel("shaft speed (1000 RPM)")
ax[2].legend(loc="upper left", fontsize=8)
fig.suptitle(f"frbfast run-up of '{case.name}' (thesis wedge, cavitation margin 1 atm, tables): "
             f"{r.stats['accepted']:,} steps", fontsize=10)
fig.tight_layout()
fig.savefig("docs/runup_example.png", dpi=110)
print("wrote docs/runup_example.png; wall", r.meta["wall_time_s"], "s")
