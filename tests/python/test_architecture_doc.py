"""docs/architecture.md draws the tree: it must name every module of scripts/nearbedlib, every
folder of cfdem_coupling/coupling and every test folder (a new one added without it fails)."""
import os
import re
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
DOC = (REPO / "docs" / "architecture.md").read_text()


def block(title):
    """The lines of the tree drawing under `title` (a line of the drawing's first column) up
    to the next one of that column."""
    lines = DOC.splitlines()
    start = next(k for k, line in enumerate(lines) if line.rstrip() == title)
    out = []
    for line in lines[start + 1:]:
        if not line.startswith(" ") or line.startswith("```"):
            break
        out.append(line)
    return "\n".join(out)


def test_every_module_of_nearbedlib_is_named():
    modules = sorted(p.stem for p in (REPO / "scripts" / "nearbedlib").glob("*.py")
                     if p.stem != "__init__")
    text = block("scripts/")
    missing = [m for m in modules if not re.search(r"\b" + m + r"\b", text)]
    assert not missing, f"docs/architecture.md does not name {missing} under scripts/"


def test_every_folder_of_the_coupling_is_named():
    base = REPO / "cfdem_coupling" / "coupling"
    folders = sorted(d.name for d in base.iterdir() if d.is_dir())
    text = block("coupling/")
    missing = [d for d in folders if not re.search(r"^\s+" + d + r"/", text, flags=re.M)]
    assert not missing, f"docs/architecture.md does not name {missing} under coupling/"


def test_every_test_folder_is_named():
    folders = sorted(d.name for d in (REPO / "tests").iterdir()
                     if d.is_dir() and not d.name.startswith(("_", ".")))
    text = block("tests/")
    missing = [d for d in folders if not re.search(r"^\s+" + d + r"/", text, flags=re.M)]
    assert not missing, f"docs/architecture.md does not name {missing} under tests/"
