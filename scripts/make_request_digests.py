"""Write tests/data/request_digests.json: random requests and the digests of the bytes they give.

The requests are drawn by a fixed pseudo-random generator over everything a request can say
(emotions at any intensity, blends, action-unit vectors, variants, both rule sets, asymmetry,
populations and mixtures, seeds as numbers and text, crops, colours, transparency, sizes,
line widths, padding). For each the file keeps its parameters and the SHA-256 of its SVG and
of its JSON manifest (and, for every tenth, of its PNG), so that tests/test_drawing.py can
show that a change meant to make drawing faster draws every one of them to the same byte.

Regenerate only when the drawings are meant to change (with the golden files):
`python scripts/make_request_digests.py --write`. Without --write it lists what differs.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import random
import sys
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from app import pipeline  # noqa: E402
from app.grammar.expression_spec import ActionUnits, Blend  # noqa: E402
from app.request import FaceRequest  # noqa: E402

TABLE = Path(__file__).resolve().parents[1] / "tests" / "data" / "request_digests.json"
COUNT = 400
PNG_EVERY = 10

EMOTIONS = ("neutral", "happiness", "sadness", "anger", "disgust", "fear", "surprise")
VARIANTS = {"happiness": ("12",), "sadness": ("6+15",), "anger": ("24", "23+25", "10+23+25", "refined"),
            "disgust": ("9", "10", "10+16+25", "refined"),
            "fear": ("20+25", "20+27", "no-20", "brows-eyes", "5+20", "refined"),
            "surprise": ("27", "no-jaw", "1+2+26", "1+2+27", "5B+26", "5B+27")}
UNITS = (1, 2, 4, 5, 6, 7, 9, 10, 12, 15, 16, 20, 23, 24, 25, 26, 27)
POPULATIONS = (None, None, "naw-18-25-female", "naw-18-25-male", "kenyan-18-30", "hk-chinese-18-35-male",
               "saudi-20-24-female", "iranian-adult", "african-american-18-30-female", "3dfn-5-male",
               "3dfn-8-female", "3dfn-33", "naw-18-25-female:30,hk-chinese-18-35-female:70",
               "kenyan-18-30-male,saudi-20-24-male,3dfn-12-female")
COLOURS = ("#000000", "#1f3a93", "navy", "#333", "dimgray")
BACKGROUNDS = ("#ffffff", "transparent", "#f0e8d8", "silver")


def _intensity(rng: random.Random) -> float:
    return rng.choice((0, 100, 50, round(rng.uniform(0, 100), 2), round(rng.uniform(0, 30), 1)))


def _expression(rng: random.Random) -> dict[str, Any]:
    kind = rng.random()
    out: dict[str, Any] = {}
    if kind < 0.55:
        emotion = rng.choice(EMOTIONS)
        out["emotion"] = emotion
        if emotion in VARIANTS and rng.random() < 0.35:
            out["variant"] = rng.choice((*VARIANTS[emotion], "random", "table-2.2"))
    elif kind < 0.8:
        names = rng.sample(EMOTIONS[1:], rng.choice((2, 2, 3)))
        out["blend"] = ",".join(f"{e}:{rng.choice((rng.randint(1, 100), round(rng.uniform(1, 100), 2)))}"
                                for e in names)
        if rng.random() < 0.2:
            out["variant"] = rng.choice(("random", "table-2.2"))
    else:
        out["emotion"] = rng.choice(("neutral", "neutral", *EMOTIONS))
    if kind >= 0.8 or rng.random() < 0.2:
        units = rng.sample(UNITS, rng.randint(1, 6))
        out["aus"] = ",".join(f"{u}:{rng.choice((100, rng.randint(1, 100), round(rng.uniform(0, 100), 2)))}"
                              for u in units)
    out["intensity"] = _intensity(rng)
    if rng.random() < 0.45:
        out["ruleset"] = rng.choice(("paper", "refined"))
    return out


def _identity(rng: random.Random) -> dict[str, Any]:
    seed = rng.choice((rng.randrange(2**63), rng.randrange(1000), f"participant-{rng.randrange(10**6)}", 2**63 - 1))
    out: dict[str, Any] = {"seed": seed}
    population = rng.choice(POPULATIONS)
    if population is not None:
        out["population"] = population
    if rng.random() < 0.3:
        out["asymmetry"] = rng.choice((1, round(rng.uniform(0, 1), 3), 0.25))
    return out


def _drawing(rng: random.Random) -> dict[str, Any]:
    out: dict[str, Any] = {"size": rng.choice((512, 512, 64, 300, rng.randint(32, 2048)))}
    if rng.random() < 0.3:
        out["crop"] = "face"
    if rng.random() < 0.25:
        out["stroke"] = rng.choice(COLOURS)
    if rng.random() < 0.25:
        out["background"] = rng.choice(BACKGROUNDS)
    if rng.random() < 0.3:
        out["line_width"] = rng.choice((0.25, 4, round(rng.uniform(0.25, 4), 3), 1.5))
    if rng.random() < 0.25:
        out["padding"] = rng.choice((0, 0.5, round(rng.uniform(0, 0.5), 3)))
    return out


def requests(count: int = COUNT, seed: int = 20261215) -> list[dict[str, Any]]:
    """`count` request parameter sets, the same ones on every run."""
    rng = random.Random(seed)
    return [{**_expression(rng), **_identity(rng), **_drawing(rng)} for _ in range(count)]


def face_request(params: dict[str, Any], fmt: str = "svg") -> FaceRequest:
    """The request the parameters name (aus and blend written as their query text)."""
    values = dict(params)
    if "aus" in values:
        values["aus"] = ActionUnits.parse(values["aus"])
    if "blend" in values:
        values["blend"] = Blend.parse(values["blend"])
    if fmt == "png":
        values["size"] = min(values["size"], 128)  # the PNG digests check the raster; small keeps them quick
    return FaceRequest.of(**values, format=fmt)


def digest(params: dict[str, Any], fmt: str) -> str:
    return hashlib.sha256(pipeline.render(face_request(params, fmt))).hexdigest()


def table() -> list[dict[str, Any]]:
    rows = []
    for k, params in enumerate(requests()):
        row = {"params": params, "svg": digest(params, "svg"), "json": digest(params, "json")}
        if k % PNG_EVERY == 0:
            row["png"] = digest(params, "png")
        rows.append(row)
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--write", action="store_true", help="overwrite the table")
    args = parser.parse_args()
    rows = table()
    old = json.loads(TABLE.read_text(encoding="utf-8")) if TABLE.exists() else []
    differ = sum(a != b for a, b in zip(rows, old)) + abs(len(rows) - len(old))
    if args.write:
        TABLE.write_text("[\n" + ",\n".join(json.dumps(r, sort_keys=True) for r in rows) + "\n]\n", encoding="utf-8")
    print(f"{len(rows)} requests, {differ} differ from {TABLE.name}{' (written)' if args.write else ''}")


if __name__ == "__main__":
    main()
