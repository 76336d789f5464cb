"""What the commands share: their output directories, the --json and analysis options."""

from __future__ import annotations

import tempfile
from pathlib import Path

from .. import params


STORE_NAME = "run.zarr"
CREATED = []  # temporary output directories this command made (removed again if a refusal leaves them empty)


def out_dir(value, prefix):
    """The output directory ``value`` (created), or a new temporary one named ``prefix...``."""
    if value is None:
        path = Path(tempfile.mkdtemp(prefix=params.safe_file_name(prefix)))
        CREATED.append(path)
        return path
    return params.make_directory("--out", value)


def remove_empty_created():
    while CREATED:
        try:
            CREATED.pop().rmdir()  # only an empty directory: nothing the user asked for is lost
        except OSError:
            pass


def analysis_args(args):
    params.positive("--t-block", args.t_block, "s")
    params.positive("--d-rpm", args.d_rpm, "RPM")
    for hz in args.whirl_hz:
        params.positive("--whirl-hz", hz, "Hz")


def add_json(p):
    p.add_argument(
        "--json", action="store_true", help="print the command's result as JSON on standard output (instead of the text table)"
    )


def add_analysis_options(p):
    p.add_argument("--t-block", type=float, default=0.05, help="FFT block length (s), default 0.05")
    p.add_argument("--d-rpm", type=float, default=1000.0, help="speed step of the waterfall (RPM), default 1000")
    p.add_argument(
        "--whirl-hz",
        type=float,
        action="append",
        default=None,
        help="shaft speed (Hz) at which to report whirl ratios (repeatable; default 1000)",
    )
    p.add_argument("--no-plots", action="store_true", help="skip the PNG plots")
