"""Write the generated reference pages of the manual: the command reference (from the argparse
parser of ``frbfast``) and the case keys (from the key tables the case loader checks against).

Run ``python docs/gen_reference.py`` after changing a command's options or a case key; the test
suite fails while the committed pages differ from what this writes, so the manual cannot drift
from ``frbfast --help`` or from what a case file accepts.
"""

import argparse
import pathlib
import sys

HERE = pathlib.Path(__file__).resolve().parent
PAGES = {"cli.md": "cli_reference", "case-keys.md": "case_keys_reference"}


def _escape(text):
    return str(text).replace("|", "\\|").replace("\n", " ")


def _option_row(action):
    if action.option_strings:
        name = ", ".join(f"`{s}`" for s in action.option_strings)
    else:
        name = f"`{action.metavar or action.dest}`"
    if action.nargs == 0:
        arg = ""
    else:
        metavar = action.metavar or action.dest.upper()
        if isinstance(metavar, tuple):
            metavar = " ".join(metavar)
        arg = f"`{metavar}`"
        if action.nargs in ("*", "+"):
            arg += " ..."
        elif isinstance(action.nargs, int) and action.nargs > 1 and not isinstance(action.metavar, tuple):
            arg = " ".join([arg] * action.nargs)
    choices = ", ".join(f"`{c}`" for c in action.choices) if action.choices else ""
    default = "" if action.default in (None, False, argparse.SUPPRESS) or action.nargs == 0 else f"`{action.default}`"
    return f"| {name} | {arg} | {_escape(action.help or '')} | {choices} | {default} |"


def cli_reference():
    """The command reference as Markdown, one section per subcommand, from the parser itself."""
    from frbfast.cli import build_parser

    ap = build_parser()
    lines = [
        "# Command reference",
        "",
        "Generated from the `frbfast` parser (`python docs/gen_reference.py`): it is what `frbfast COMMAND "
        "--help` prints, as tables. Every command exits 0 on success, 2 on a refused input (one line naming "
        "the parameter, its value and what is allowed) and 1 when a run stops early (its partial results stay "
        "readable).",
        "",
    ]
    sub = next(a for a in ap._actions if isinstance(a, argparse._SubParsersAction))
    helps = {c.dest: c.help for c in sub._choices_actions}
    top = [a for a in ap._actions if a.option_strings and not isinstance(a, argparse._HelpAction)]
    if top:
        lines += ["## frbfast", "", "| option | argument | meaning | choices | default |", "|---|---|---|---|---|"]
        lines += [_option_row(a) for a in top]
        lines.append("")
    for name, p in sub.choices.items():
        lines += [f"## frbfast {name}", "", _escape(helps.get(name, "")) + ".", "", "```", p.format_usage().strip(), "```", ""]
        rows = [a for a in p._actions if not isinstance(a, argparse._HelpAction)]
        if rows:
            lines += ["| option | argument | meaning | choices | default |", "|---|---|---|---|---|"]
            lines += [_option_row(a) for a in rows]
            lines.append("")
    return "\n".join(lines)


def _key_table(keys, values):
    rows = ["| key | meaning (units) | in `point_mass` |", "|---|---|---|"]
    for k, v in keys.items():
        val = values.get(k)
        shown = "" if val is None else f"`{_escape(val)}`"
        rows.append(f"| `{k}` | {_escape(v)} | {shown} |")
    return rows


def case_keys_reference():
    """Every key a case file accepts, by case kind, with its meaning and units, from the loader's tables."""
    import tomllib
    from importlib import resources
    from frbfast import cases, thermal_params
    from frbfast.cases import rotor

    with resources.files("frbfast.cases").joinpath("thesis.toml").open("rb") as f:
        thesis = tomllib.load(f)
    pm = thesis.get("point_mass", {})
    base = thesis.get(pm.get("base", ""), {}) if isinstance(pm.get("base"), str) else {}
    values = dict(base, **pm)
    lines = [
        "# Case keys",
        "",
        "Generated from the tables the case loader checks every file against (`python docs/gen_reference.py`). "
        'A case is a flat TOML table of SI values; `base = "point_mass"` starts from a bundled case and '
        "`--set key=value` overrides any key on the command line. A key that a case kind does not take is "
        "refused with the nearest allowed key. The last column is the thesis's point-mass case (table 4.3 "
        "of the thesis) where it sets the key; a key it leaves out takes the default its description names.",
        "",
        "## Point-mass cases (one FRB, the thesis's model)",
        "",
    ]
    lines += _key_table(cases.POINT_MASS_KEYS, values)
    lines += ["", "## Thermal keys (any case: they turn the thermal films on)", ""]
    lines += _key_table(thermal_params.THERMAL_KEYS, {})
    lines += [
        "",
        "## Rotor cases (a shaft with wheels on one or more FRBs, e.g. `turbocharger`)",
        "",
        "A rotor case takes the point-mass keys except `m_shaft` and `unbalance_kgm` (the shaft and its "
        'wheels carry them; its `film_model` defaults to `"finite"`, the finite-length film at each film\'s L/D, '
        "unless its outer films are sealed), and these:",
        "",
    ]
    lines += _key_table(rotor.ROTOR_ONLY_KEYS, {})
    extra = {k: v for k, v in cases.BEAM_KEYS.items() if k not in cases.POINT_MASS_KEYS and k not in thermal_params.THERMAL_KEYS}
    lines += [
        "",
        "## Finite-element cases (the thesis's demonstrator)",
        "",
        "A finite-element case takes the point-mass keys, the thermal keys and these:",
        "",
    ]
    lines += _key_table(extra, {})
    lines += ["", "## Sweep specifications", ""]
    lines += _key_table(cases.SWEEP_KEYS, {})
    return "\n".join(lines)


def pages():
    """{file name: Markdown} of every generated page."""
    return {name: globals()[fn]() + "\n" for name, fn in PAGES.items()}


def main():
    for name, text in pages().items():
        (HERE / name).write_text(text)
        print(f"wrote {HERE / name}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
