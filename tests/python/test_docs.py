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
