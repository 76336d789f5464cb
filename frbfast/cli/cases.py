"""``frbfast cases``: the bundled cases."""

from __future__ import annotations

import json

from . import common


def register(sub):
    """Add the command's parser to the subparsers ``sub``."""
    p = sub.add_parser("cases", help="list the bundled cases with their descriptions")
    common.add_json(p)
    p.set_defaults(func=run)


def run(args):
    from ..cases import bundled_descriptions

    d = bundled_descriptions()
    if args.json:
        print(json.dumps(d, indent=2))
        return 0
    for name, v in d.items():
        print(f"{name:<14s} {v['kind']:<18s} {v['description']}")
    return 0
