"""The documentation stays true: the variable table is generated, the examples run."""
import subprocess
import sys
from pathlib import Path

from saltpipe.io import variables_markdown

ROOT = Path(__file__).resolve().parents[1]


def test_docs_variables_md_is_what_the_generator_writes():
    committed = (ROOT / "docs" / "variables.md").read_text()
    assert committed == variables_markdown(), "regenerate it: python docs/make_variables.py"
