"""Write the table of scenes into README.md (between its ``scenes:begin`` / ``scenes:end``
markers) from the two registries, :func:`verification.scenes.scene_table`:

    python scripts/scene_table.py          # rewrite the README's table
    python scripts/scene_table.py --check  # exit 1 if the README's table is not current

``tests/test_scene_table.py`` fails while the README's table differs from the registries.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from hybrid.output import write_atomic  # noqa: E402
from verification.scenes import scene_table  # noqa: E402

BEGIN, END = "<!-- scenes:begin -->\n", "<!-- scenes:end -->\n"


def split(text: str) -> tuple[str, str, str]:
    """The README ``text`` before the table, the table, and after it (ValueError without
    exactly one pair of markers)."""
    if text.count(BEGIN) != 1 or text.count(END) != 1 or text.index(BEGIN) > text.index(END):
        raise ValueError(f"README.md needs one {BEGIN.strip()} ... {END.strip()} block")
    head, rest = text.split(BEGIN)
    table, tail = rest.split(END)
    return head + BEGIN, table, END + tail


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python scripts/scene_table.py", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--check", action="store_true", help="only check; exit 1 if out of date")
    args = ap.parse_args(argv)
    readme = ROOT / "README.md"
    head, table, tail = split(readme.read_text())
    if table == scene_table():
        return 0
    if args.check:
        print("README.md: the table of scenes is out of date; run python scripts/scene_table.py",
              file=sys.stderr)
        return 1
    write_atomic(readme, head + scene_table() + tail)
    print(f"wrote the table of scenes into {readme}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
