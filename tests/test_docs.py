"""The front door and the manual: README within its size, generated reference pages equal to what the
parser and the key tables give, every page the README links present, no text about how the project
is made."""

import argparse
import importlib.util
import pathlib
import re

ROOT = pathlib.Path(__file__).resolve().parents[1]


def _generator():
    spec = importlib.util.spec_from_file_location("gen_reference", ROOT / "docs" / "gen_reference.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_generated_pages_match_the_parser_and_the_key_tables():
    for name, text in _generator().pages().items():
        committed = (ROOT / "docs" / name).read_text()
        assert committed == text, f"docs/{name} is stale: run python docs/gen_reference.py"


def test_the_command_reference_names_every_option_of_every_command():
    from frbfast.cli import build_parser

    page = (ROOT / "docs" / "cli.md").read_text()
    ap = build_parser()
    sub = next(a for a in ap._actions if isinstance(a, argparse._SubParsersAction))
    assert sub.choices
    for name, p in sub.choices.items():
        section = page.split(f"## frbfast {name}\n", 1)[1].split("\n## ", 1)[0]
        for action in p._actions:
            for opt in action.option_strings:
                if opt not in ("-h", "--help"):
                    assert f"`{opt}`" in section, (name, opt)


def test_readme_is_a_front_door():
    text = (ROOT / "README.md").read_text()
    assert len(text.splitlines()) <= 150
    for target in re.findall(r"\]\(([^)#]+)\)", text):
        if not target.startswith("http"):
            assert (ROOT / target).exists(), target
    assert "python -m pytest" in text


def test_no_text_about_how_the_project_is_made():
    pattern = re.compile(r"\bsessions?\b|\bissue \d|\bthis stop\b|\bstop's\b|\bthis machine\b|'s note\b", re.I)
    files = [ROOT / "README.md", ROOT / "benchmarks" / "RESULTS.md", *sorted((ROOT / "docs").glob("*.md"))]
    for f in files:
        for i, line in enumerate(f.read_text().splitlines(), 1):
            assert not pattern.search(line), f"{f.relative_to(ROOT)}:{i}: {line.strip()}"
