"""Every relative Markdown link of README.md, docs/*.md and cases/*/README.md points to a file that
exists and, where it has a #anchor, to a heading of that file (GitHub's anchors: lowercase, spaces
to '-', punctuation other than '-' and '_' dropped, '-1', '-2', ... after a repeated heading)."""
import re
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
PAGES = sorted([REPO / "README.md", *(REPO / "docs").glob("*.md"),
                *(REPO / "cases").glob("*/README.md")])
LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)\)")
HEADING = re.compile(r"^#{1,6}\s+(.*?)\s*#*\s*$")


def prose(text):
    """(line number, line) of the lines outside fenced code blocks."""
    out, fenced = [], False
    for number, line in enumerate(text.splitlines(), start=1):
        if line.lstrip().startswith("```"):
            fenced = not fenced
            continue
        if not fenced:
            out.append((number, line))
    return out


def anchor(heading):
    heading = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", heading)
    return re.sub(r"[^\w\- ]", "", heading.lower()).replace(" ", "-")


def anchors(path):
    seen, out = {}, set()
    for _, line in prose(path.read_text()):
        m = HEADING.match(line)
        if m:
            a = anchor(m.group(1))
            n = seen.get(a, 0)
            seen[a] = n + 1
            out.add(a if n == 0 else f"{a}-{n}")
    return out


def links(path):
    for number, line in prose(path.read_text()):
        for target in LINK.findall(re.sub(r"`[^`]*`", "", line)):
            if not re.match(r"[a-z]+:", target):
                yield number, target


def test_the_anchor_rule():
    assert anchor("Run time against error (`nearbed bench accuracy`)") == \
        "run-time-against-error-nearbed-bench-accuracy"
    assert anchor("Cost model: 10^8 grains on 1000 ranks") == "cost-model-108-grains-on-1000-ranks"
    assert anchor("Numerical settings (Allrun options)") == "numerical-settings-allrun-options"


@pytest.mark.parametrize("page", PAGES, ids=lambda p: str(p.relative_to(REPO)))
def test_every_relative_link_resolves(page):
    broken = []
    for line, target in links(page):
        file, _, frag = target.partition("#")
        dest = (page.parent / file).resolve() if file else page
        if not dest.exists():
            broken.append(f"line {line}: {target}: no file {dest.relative_to(REPO)}")
        elif frag and dest.suffix == ".md" and frag not in anchors(dest):
            broken.append(f"line {line}: {target}: no heading #{frag} in {dest.relative_to(REPO)}")
    assert not broken, f"{page.relative_to(REPO)}: broken links:\n" + "\n".join(broken)
