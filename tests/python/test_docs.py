# SPDX-License-Identifier: GPL-2.0-or-later
"""The documentation is current: the key table generated from the schema,
and every file or folder of the repository the documents name exists."""
import re
from pathlib import Path

from collapse.case import schema_markdown

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"
DOCUMENTS = [ROOT / "README.md"] + sorted(DOCS.glob("*.md")) + sorted(ROOT.glob("*/README.md"))
# a path in backticks that starts with a folder of the repository (or of the
# DEM plugin, named relative to it); OUT/, DIR/ ... are placeholders
PATH = re.compile(r"`((?:common|sph|liggghts_plugin|scripts|tests|cases|docs|contact|src|lammps)/[A-Za-z0-9_.\-/]*"
                  r"|[A-Za-z0-9_\-/]+\.(?:cpp|hpp|h|py|toml|in|sh))`")


def test_case_key_table_is_current():
    text = (DOCS / "case_format.md").read_text()
    assert text.endswith(schema_markdown()), "regenerate the key table of docs/case_format.md (command in the file)"


def exists(doc, p):
    bases = [ROOT, doc.parent] + [d for d in ROOT.iterdir() if d.is_dir() and not d.name.startswith(".")]
    return any((b / p).exists() for b in bases)


def test_named_files_exist():
    missing = []
    for doc in DOCUMENTS:
        for m in PATH.finditer(doc.read_text()):
            p = m.group(1).rstrip("/")
            if "/" in p and not exists(doc, p):
                missing.append("%s: %s" % (doc.relative_to(ROOT), p))
    assert not missing, "documents name files that are not in the repository:\n" + "\n".join(missing)


# a code name in backticks (a function, type or Class::member), and a file
IDENT = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*(?:::[A-Za-z_][A-Za-z0-9_]*)*$")
# a source file, or one of the project's extensionless scripts (scripts/compare)
FILE = re.compile(r"^(?:[A-Za-z0-9_\-/.]+\.(?:cpp|hpp|h|py|toml|in)|scripts/[a-z_]+)$")


def test_architecture_names_code_that_exists():
    """Every function or type a row of docs/architecture.md names is in the
    files that row names (a bare file name is in the folder of the file
    named before it)."""
    stale = []
    for line in (DOCS / "architecture.md").read_text().splitlines():
        if not line.startswith("|") or line.startswith("|---"):
            continue
        ticks = re.findall(r"`([^`]+)`", line)
        files, folder = [], ROOT
        for t in ticks:
            if FILE.match(t):
                if "/" in t:
                    folder = (ROOT / t).parent
                files.append(ROOT / t if "/" in t else folder / t)
        if not files:
            continue
        text = "\n".join(p.read_text() for p in files if p.exists())
        for t in ticks:
            if FILE.match(t) or not IDENT.match(t):
                continue
            if not all(re.search(r"\b%s\b" % re.escape(part), text) for part in t.split("::")):
                stale.append(f"{t} (not in {', '.join(str(p.relative_to(ROOT)) for p in files)})")
    assert not stale, "docs/architecture.md names code that is not where it says:\n" + "\n".join(stale)
