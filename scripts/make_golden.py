"""Write the golden SVG files that tests/test_golden.py compares byte for byte.

Regenerate only on purpose, when a change to the model or the renderer is meant to change
the drawings: `python scripts/make_golden.py --write`, then look at the faces and commit
them with the change that explains them. Without --write it lists what would change.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from app.grammar.expression import ExpressionSpec
from app.pipeline import face_svg
from app.render.svg import RenderOptions

GOLDEN = Path(__file__).resolve().parents[1] / "tests" / "golden"


def cases() -> list[dict]:
    return json.loads((GOLDEN / "cases.json").read_text(encoding="utf-8"))


def render(case: dict) -> bytes:
    spec = ExpressionSpec(**case["spec"])
    return face_svg(case["seed"], spec, RenderOptions(**case.get("options", {})), case.get("population"))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--write", action="store_true", help="overwrite the golden files")
    args = parser.parse_args()
    changed = 0
    for case in cases():
        path = GOLDEN / f"{case['name']}.svg"
        data = render(case)
        if not path.exists() or path.read_bytes() != data:
            changed += 1
            print(f"{'writing' if args.write else 'differs'}: {path.name}")
            if args.write:
                path.write_bytes(data)
    print(f"{changed} of {len(cases())} golden files {'written' if args.write else 'differ'}")


if __name__ == "__main__":
    main()
