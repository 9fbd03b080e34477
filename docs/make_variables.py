"""Write docs/variables.md from the variable table of saltpipe.io (names, units, scales, long
names).

    python docs/make_variables.py

tests/test_docs.py fails when the committed file differs from what this writes.
"""
from pathlib import Path

from saltpipe.io import variables_markdown

if __name__ == "__main__":
    path = Path(__file__).resolve().with_name("variables.md")
    path.write_text(variables_markdown())
    print(f"wrote {path}")
