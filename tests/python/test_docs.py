# SPDX-License-Identifier: GPL-2.0-or-later
"""The documentation that is generated from the schema is current."""
from pathlib import Path

from collapse.case import schema_markdown

DOCS = Path(__file__).resolve().parents[2] / "docs"


def test_case_key_table_is_current():
    text = (DOCS / "case_format.md").read_text()
    assert text.endswith(schema_markdown()), "regenerate the key table of docs/case_format.md (command in the file)"


def test_readme_first_lines_give_the_two_commands():
    lines = (DOCS.parent / "README.md").read_text().splitlines()[:12]
    assert any("./run.sh" in l for l in lines) and any("./test.sh" in l for l in lines)
    assert "./test.sh" in (DOCS.parent / ".ci" / "run").read_text()
