"""How far apart the drawings of two emotions are, per rule set and face region.

For each pair the paper's volunteers confused (fear/surprise, disgust/anger, anger/neutral;
its Table 4.1) and a few it did not, prints per region the root-mean-square distance in mm
between the two expressions' control points, averaged over identities, and the number of
strokes one face draws that the other does not (wrinkles: forehead, between the brows,
crow's feet, nose, nasolabial). It is not a recognition rate: it says how much, and where, the
line drawing changes between two emotions, which is what a viewer has to go on.

Usage: python scripts/distinctness.py [--seeds 200] [--intensity 100]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from app.grammar.expression import ExpressionSpec, express
from app.grammar.face_model import face_model
from app.grammar.identity import build_identity

PAIRS = (("fear", "surprise"), ("disgust", "anger"), ("anger", "neutral"),
         ("fear", "neutral"), ("disgust", "neutral"), ("surprise", "neutral"), ("happiness", "sadness"))
REGIONS = {
    "brows": ("brow_l", "brow_r"),
    "eyes": ("eye_upper_l", "eye_lower_l", "eye_upper_r", "eye_lower_r", "lid_lower_l", "lid_lower_r"),
    "nose": ("nose_l", "nose_r"),
    "mouth": ("lip_upper_outer", "lip_upper_inner", "lip_lower_inner", "lip_lower_outer"),
    "outline": ("contour",),
}


def region_index() -> dict[str, np.ndarray]:
    curves = face_model().curves
    return {r: np.unique(np.concatenate([curves[c].index for c in names])) for r, names in REGIONS.items()}


def rms(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.sum((a - b) ** 2, axis=1))))


def wrinkle_difference(fa, fb) -> int:
    wa = {c.name for c in fa.curves if c.kind == "wrinkle" and fa.widths[c.name] > 0}
    wb = {c.name for c in fb.curves if c.kind == "wrinkle" and fb.widths[c.name] > 0}
    return len(wa ^ wb)


def table(seeds: int, intensity: float) -> dict[str, dict[tuple[str, str], dict[str, float]]]:
    regions = region_index()
    out: dict[str, dict] = {}
    for rs in ("paper", "refined"):
        rows = {}
        for a, b in PAIRS:
            acc = {r: [] for r in regions} | {"wrinkles": []}
            for seed in range(seeds):
                ident = build_identity(seed)
                fa = express(ident, ExpressionSpec(a, intensity, ruleset=rs))
                fb = express(ident, ExpressionSpec(b, intensity, ruleset=rs))
                for r, idx in regions.items():
                    acc[r].append(rms(fa.points[idx], fb.points[idx]))
                acc["wrinkles"].append(wrinkle_difference(fa, fb))
            rows[(a, b)] = {k: float(np.mean(v)) for k, v in acc.items()}
        out[rs] = rows
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=200)
    parser.add_argument("--intensity", type=float, default=100.0)
    args = parser.parse_args()
    result = table(args.seeds, args.intensity)
    cols = [*REGIONS, "wrinkles"]
    print(f"RMS distance between control points (mm) per region, and strokes drawn by one face only, "
          f"mean over {args.seeds} identities, intensity {args.intensity:g}; paper / refined")
    print("| pair | " + " | ".join(cols) + " |\n|---|" + "---|" * len(cols))
    for pair in PAIRS:
        p, r = result["paper"][pair], result["refined"][pair]
        cells = [f"{p[c]:.1f} / **{r[c]:.1f}**" for c in cols]
        print(f"| {pair[0]} - {pair[1]} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
