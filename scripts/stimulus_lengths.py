"""How close random faces come to their stimulus length (app.padding), per drawing style and format.

Usage: python scripts/stimulus_lengths.py [--faces 40] [--seed 4] [--by-emotion]

For each style and format: the padded length, the longest face's share of it over all styles so
far, and how many faces would have gone up the ladder (longer than the floor less the padding's
frame). Faces are drawn at random over every population, both rule sets, every emotion at 100%
or a random intensity, with a random variant or five extra units at 100% on a third of them.

With --by-emotion: what the padding hides instead, the faces' own lengths (min-max) by emotion at
100% in the default drawing, over --faces seeds of the default population.
"""

from __future__ import annotations

import argparse
import random
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from app import pipeline
from app.api.face_params import parse_face
from app.errors import InputError
from app.forms.vocabulary import ANSWER_CHOICES
from app.model_docs import DOCUMENTS
from app.padding import floor_length

STYLES = ("size=512", "size=256", "size=128&line_width=4", "size=512&crop=face&line_width=4&stroke=red&background=navy",
          "size=300&background=transparent", "size=512&line_width=0.25&stroke=%23808080&background=%23818181",
          "size=64", "size=1024&crop=face")
EXTRA = ("", "&variant=random", "&aus=12:100,26:100,5:100,9:100,4:100")


def by_emotion(faces: int, rng: random.Random) -> None:
    print("| emotion | PNG 512 px, bytes | SVG, bytes |\n|---|---:|---:|")
    seeds = [rng.randrange(10**9) for _ in range(faces)]
    for emotion in ANSWER_CHOICES:
        shown = "" if emotion == "neutral" else f"&emotion={emotion}&intensity=100"
        cells = []
        for fmt in ("png", "svg"):
            lengths = [len(pipeline.render(parse_face(f"seed={seed}{shown}", fmt))) for seed in seeds]
            cells.append(f"{min(lengths):,}-{max(lengths):,}")
        print(f"| {emotion} | {cells[0]} | {cells[1]} |", flush=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--faces", type=int, default=40, help="faces per style and format")
    parser.add_argument("--seed", type=int, default=4)
    parser.add_argument("--by-emotion", action="store_true", help="the faces' own lengths by emotion instead")
    args = parser.parse_args()
    rng = random.Random(args.seed)
    if args.by_emotion:
        by_emotion(args.faces, rng)
        return
    populations = [p["id"] for p in DOCUMENTS["populations"]()["populations"]]
    worst, over, drawn = 0.0, 0, 0
    print("| style | format | padded to, bytes | longest so far / padded | over | faces |\n|---|---|---:|---:|---:|---:|")
    for style in STYLES:
        for fmt in ("png", "svg"):
            floor = floor_length(fmt, parse_face(style, fmt).drawing)
            for _ in range(args.faces):
                emotion = rng.choice(ANSWER_CHOICES)
                intensity = rng.choice([100, rng.randint(1, 100)])
                shown = "" if emotion == "neutral" else f"&emotion={emotion}&intensity={intensity}{rng.choice(EXTRA)}"
                query = (f"{style}&seed={rng.randrange(10**9)}&population={rng.choice(populations)}"
                         f"&ruleset={rng.choice(['paper', 'refined'])}{shown}")
                try:
                    request = parse_face(query, fmt)
                except InputError:
                    continue  # a variant the emotion lacks
                length = len(pipeline.render(request))
                drawn += 1
                worst = max(worst, length / floor)
                over += length + (12 if fmt == "png" else 0) > floor
            print(f"| {style} | {fmt} | {floor:,} | {worst:.3f} | {over} | {drawn} |", flush=True)


if __name__ == "__main__":
    main()
