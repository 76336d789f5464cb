"""Design sweeps on Dask: many run-ups of one base case, one row of results per run.

A sweep is a base case plus runs. Its spec (TOML) has a ``[sweep]`` table and one way of
making the runs (they can be combined):

    [sweep]
    name = "clearances"          # optional, default the file name
    base = "point_mass"          # bundled case or case file (path.toml[:section])
    film = "table"               # optional run options: film method, t_end (s), dt (s, output
    t_end = 9.0                  #   interval), h_min (s, smallest step); and whirl_hz (shaft
                                 #   speeds, Hz, of the reported whirl ratios)
    set = { mu_inner = 0.01 }    # optional: overrides applied to every run

    [[variants]]                 # one at a time (the thesis's way); a "reference" run is added
    name = "larger L_inner"      # (a variant may also change a run option, e.g. film = "exact")
    L_inner = 7e-3

    [grid]                       # full factorial grid of the listed values
    C_inner = [10e-6, 15e-6, 20e-6]

    [sample]                     # Latin hypercube ("lhs") or Monte Carlo ("montecarlo") samples
    method = "lhs"               # of uniform ranges [lo, hi]
    n = 20
    seed = 0
    C_inner = [12e-6, 18e-6]

The bundled one-at-a-time study ``sensitivity`` (thesis section 4.6) is a spec too:
``frbfast sweep sensitivity``.

Execution: every run is a Dask task (``dask.distributed``): with no scheduler address an
embedded ``LocalCluster`` of single-threaded worker processes on this machine, else the cluster
at the address. Each run writes its own result store (``runs/<id>/run.zarr``) and its row
(``runs/<id>/row.json``); the sweep table is rewritten (``sweep.zarr`` and ``sweep.csv``) as rows
arrive. A run that fails is a row with status "failed" and its error message; it does not stop
the sweep. A restarted sweep skips the runs whose row exists. Workers that die are replaced
and their task retried by Dask (``retries``).

Row columns: index, name, run_id, the varied parameters, status, error, analysis_error,
jump_speed_rpm (where the ring-in-housing whirl vanishes; else the last change of the dominant
whirl's body; NaN if neither), jump_speeds_rpm (all, ";"-separated), wr1_at_<hz>hz and
wr2_at_<hz>hz (whirl ratios of whirl 1 = ring in housing and whirl 2 = shaft in ring),
frsr_min, frsr_max, eps_s_max, eps_r_max, eps_s_star_max, peak_pressure_inner_pa,
peak_pressure_outer_pa, wall_time_s, t_reached_s.
"""

from .execute import SCHEDULER_PROTOCOLS, SCHEDULER_TIMEOUT_S, SchedulerError, SweepResult, check_scheduler_address, sweep
from .run import primary_jump, run_one
from .spec import OUTPUTS, RUN_KEYS, RunSpec, SweepSpec, build_spec, load_spec
from .surface import N_PERMUTATIONS, SIGNIFICANCE, ResponseSurface, response_surface
from .table import format_table, read_table, tornado_bars, tornado_panels, write_table

__all__ = [
    "sweep",
    "load_spec",
    "build_spec",
    "run_one",
    "primary_jump",
    "response_surface",
    "ResponseSurface",
    "format_table",
    "read_table",
    "write_table",
    "tornado_bars",
    "tornado_panels",
    "check_scheduler_address",
    "SchedulerError",
    "SweepSpec",
    "RunSpec",
    "SweepResult",
    "OUTPUTS",
    "RUN_KEYS",
    "SCHEDULER_PROTOCOLS",
    "SCHEDULER_TIMEOUT_S",
    "N_PERMUTATIONS",
    "SIGNIFICANCE",
]
