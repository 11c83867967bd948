"""Find drawings that do not hold together: parts that cross, parts outside the head, pupils outside the eye.

Usage: python scripts/defects.py [--count 2000] [--seed 0] [--worst 10]
       python scripts/defects.py --count 100 --emotion surprise --intensity 100 --ruleset paper

Draws `count` random faces (random action-unit vectors with FACS letters A-E, blends, single
emotions at random intensities and variants, asymmetry 0-1, every population, both rule sets,
random seeds), samples every drawn stroke's cubic Bezier segments into a fine polyline, and
counts:

- crossing: two drawn strokes cross (touching at a control point they share, as the lips do
  at the corners, is not a crossing; a stroke crossing the head outline is outside-head);
- self-crossing: a stroke crosses itself;
- outside-head: a stroke or pupil centre lies outside the head outline (by how many mm);
- pupil-outside: a pupil's centre lies outside its eye opening (by how many mm);
- chin-notch: the outline dents upward at the chin (by how many mm).

Prints the number of faces with each kind of defect and the worst cases, each with the
`python -m app face` command that draws it. With --emotion, --blend or --aus it draws that one
request for seeds 0 .. count-1 instead (how often a given face fails).
tests/test_faces_hold_together.py runs the same checks.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from app.depict import depict
from app.grammar.emotions import emotion_catalogue
from app.grammar.expression import ExpressedFace, ExpressionSpec, express
from app.grammar.face_model import face_model
from app.grammar.frame import frame_for
from app.grammar.identity import build_identity
from app.grammar.norms import anthropometry
from app.render.paths import scene_beziers
from app.render.scene import Scene

SAMPLES = 12  # chords per Bezier segment: they deviate from the curve by a few hundredths of a mm
SHARED_POINT_MM = 0.3  # curves that share a control point may meet within this distance of it
COINCIDENT_MM = 1e-6  # two strokes this close everywhere are drawn as one line
LETTERS = "ABCDE"
KINDS = ("crossing", "self-crossing", "outside-head", "pupil-outside", "chin-notch")


@dataclass(frozen=True)
class Request:
    seed: int
    population: str
    asymmetry: float
    spec: ExpressionSpec

    def command(self) -> str:
        s, parts = self.spec, [f"--seed {self.seed}", f"--population {self.population}"]
        if self.asymmetry:
            parts.append(f"--asymmetry {self.asymmetry:g}")
        if s.blend:
            parts.append("--blend " + ",".join(f"{e}:{w:g}" for e, w in s.blend.items()))
        elif s.emotion != "neutral":
            parts.append(f"--emotion {s.emotion}")
        if s.intensity != 100:
            parts.append(f"--intensity {s.intensity:g}")
        if s.variant:
            parts.append(f"--variant {s.variant}")
        if s.aus:
            parts.append("--aus " + ",".join(f"{au}:{_au_text(v)}" for au, v in sorted(s.aus.items())))
        parts.append(f"--ruleset {s.ruleset}")
        return "python -m app face " + " ".join(parts) + " -o x.png"


@dataclass(frozen=True)
class Defect:
    kind: str
    what: str  # the strokes involved
    amount: float  # mm (crossings: the number of crossing points)


def _au_text(v: float) -> str:
    letters = emotion_catalogue().letters
    for letter, value in letters.items():
        if value == v:
            return letter
    return f"{v * 100:g}"


# --- random requests ---------------------------------------------------------------------------

def random_request(rng: np.random.Generator) -> Request:
    """One request as a user could send it: mostly strong, often combined, sometimes extreme."""
    cat = emotion_catalogue()
    emotions = list(cat.emotions)
    letters = cat.letters
    known = cat.known_aus
    kind = rng.choice(["aus", "emotion+aus", "blend", "emotion", "extreme"], p=[0.3, 0.15, 0.2, 0.25, 0.1])
    emotion, intensity, blend, aus, variant = "neutral", 100.0, None, None, None
    if kind in ("emotion", "emotion+aus"):
        emotion = str(rng.choice(emotions))
        intensity = float(rng.choice([25.0, 50.0, 75.0, 100.0, round(float(rng.uniform(0, 100)), 1)]))
        if rng.random() < 0.4:
            variant = "random"
    if kind == "blend":
        names = rng.choice(emotions[1:], size=int(rng.integers(2, 4)), replace=False)
        blend = {str(e): float(rng.choice([50.0, 100.0, round(float(rng.uniform(10, 100)))])) for e in names}
        intensity = float(rng.choice([50.0, 100.0, round(float(rng.uniform(0, 100)), 1)]))
    if kind in ("aus", "emotion+aus"):
        chosen = [au for au in known if rng.random() < 0.35] or [int(rng.choice(known))]
        aus = {au: float(letters[str(rng.choice(list(LETTERS)))]) for au in chosen}
    if kind == "extreme":
        chosen = [au for au in known if rng.random() < 0.7] or list(known)
        aus = {au: letters["E"] for au in chosen}
    populations = list(anthropometry().populations)
    asymmetry = 0.0 if rng.random() < 0.3 else round(float(rng.uniform(0, 1)), 2)
    if rng.random() < 0.2:
        asymmetry = 1.0
    spec = ExpressionSpec(emotion, intensity, variant, blend, aus, str(rng.choice(["paper", "refined"])))
    return Request(int(rng.integers(0, 10**6)), str(rng.choice(populations)), asymmetry, spec)


def draw(request: Request) -> tuple[ExpressedFace, Scene]:
    face = express(build_identity(request.seed, request.population, request.asymmetry), request.spec)
    return face, depict(face, frame_for(face.identity, face.ruleset.id))


# --- geometry ----------------------------------------------------------------------------------

@lru_cache(maxsize=1)
def _bernstein() -> np.ndarray:
    t = np.linspace(0.0, 1.0, SAMPLES + 1)[:, None]
    return np.hstack([(1 - t) ** 3, 3 * t * (1 - t) ** 2, 3 * t ** 2 * (1 - t), t ** 3])  # (S+1, 4)


def sample(segments: np.ndarray) -> np.ndarray:
    """A polyline through the Bezier segments (k, 4, 2), SAMPLES chords per segment."""
    pts = np.einsum("sj,kjd->ksd", _bernstein(), segments)  # (k, S+1, 2)
    return np.concatenate([pts[:, :-1].reshape(-1, 2), pts[-1:, -1]])


def _crossings(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Points where polyline a properly crosses polyline b (touching or overlapping is not crossing)."""
    p, r = a[:-1], a[1:] - a[:-1]
    q, s = b[:-1], b[1:] - b[:-1]
    denom = r[:, None, 0] * s[None, :, 1] - r[:, None, 1] * s[None, :, 0]
    qp = q[None, :, :] - p[:, None, :]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (qp[..., 0] * s[None, :, 1] - qp[..., 1] * s[None, :, 0]) / denom
        u = (qp[..., 0] * r[:, None, 1] - qp[..., 1] * r[:, None, 0]) / denom
    hit = (denom != 0) & (t > 0) & (t < 1) & (u > 0) & (u < 1)
    i, _ = np.nonzero(hit)
    return p[i] + t[hit][:, None] * r[i]


def _self_crossings(a: np.ndarray, closed: bool) -> np.ndarray:
    p, r = a[:-1], a[1:] - a[:-1]
    n = len(p)
    denom = r[:, None, 0] * r[None, :, 1] - r[:, None, 1] * r[None, :, 0]
    qp = p[None, :, :] - p[:, None, :]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (qp[..., 0] * r[None, :, 1] - qp[..., 1] * r[None, :, 0]) / denom
        u = (qp[..., 0] * r[:, None, 1] - qp[..., 1] * r[:, None, 0]) / denom
    i, j = np.indices((n, n))
    far = j > i + 1
    if closed:
        far &= ~((i == 0) & (j == n - 1))
    hit = far & (denom != 0) & (t > 0) & (t < 1) & (u > 0) & (u < 1)
    ii, _ = np.nonzero(hit)
    return p[ii] + t[hit][:, None] * r[ii]


def inside(points: np.ndarray, polygon: np.ndarray) -> np.ndarray:
    """Even-odd rule: which points lie inside the closed polygon (its last point repeats the first)."""
    a, b = polygon[:-1], polygon[1:]
    x, y = points[:, None, 0], points[:, None, 1]
    straddles = (a[None, :, 1] > y) != (b[None, :, 1] > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        x_cross = a[None, :, 0] + (y - a[None, :, 1]) * (b[None, :, 0] - a[None, :, 0]) / (b[None, :, 1] - a[None, :, 1])
    return (np.count_nonzero(straddles & (x < x_cross), axis=1) % 2) == 1


def distance_to(points: np.ndarray, polyline: np.ndarray) -> np.ndarray:
    a, d = polyline[:-1], polyline[1:] - polyline[:-1]
    rel = points[:, None, :] - a[None, :, :]
    t = np.clip(np.sum(rel * d[None], axis=2) / np.maximum(np.sum(d * d, axis=1), 1e-18)[None], 0.0, 1.0)
    nearest = a[None] + t[..., None] * d[None]
    return np.min(np.linalg.norm(points[:, None, :] - nearest, axis=2), axis=1)


def _box(a: np.ndarray) -> np.ndarray:
    return np.concatenate([a.min(axis=0), a.max(axis=0)])


def defects(face: ExpressedFace, scene: Scene) -> list[Defect]:
    """Every defect of one drawing (see the module docstring)."""
    out: list[Defect] = []
    model = face_model().curves
    drawn = [(s, seg) for s, seg in zip(scene.strokes, scene_beziers(scene)) if s.width > 0]
    lines = {s.name: sample(seg) for s, seg in drawn}
    boxes = {name: _box(pl) for name, pl in lines.items()}
    # A stroke crossing the head outline has points outside it: the outside-head check finds it.
    names = [n for n in lines if n != "contour"]
    for k, na in enumerate(names):
        for nb in names[k + 1:]:
            ba, bb = boxes[na], boxes[nb]
            if ba[0] > bb[2] or bb[0] > ba[2] or ba[1] > bb[3] or bb[1] > ba[3]:
                continue
            if lines[na].shape == lines[nb].shape and np.abs(lines[na] - lines[nb]).max() < COINCIDENT_MM:
                continue  # closed lips: the two inner lines are one line, they touch along it
            hits = _crossings(lines[na], lines[nb])
            shared = set(model[na].points) & set(model[nb].points)
            for p in shared:
                if len(hits):
                    hits = hits[np.linalg.norm(hits - face.point(p), axis=1) > SHARED_POINT_MM]
            if len(hits):
                out.append(Defect("crossing", f"{na} x {nb}", float(len(hits))))
    for s, _ in drawn:
        hits = _self_crossings(lines[s.name], s.closed)
        if len(hits):
            out.append(Defect("self-crossing", s.name, float(len(hits))))
    head = lines.get("contour")
    if head is not None:
        for name, pl in lines.items():
            if name == "contour":
                continue
            outside = ~inside(pl, head)
            if outside.any():
                out.append(Defect("outside-head", name, float(distance_to(pl[outside], head).max())))
        centres = np.array([c.center for c in scene.circles]).reshape(-1, 2)
        for c, out_ in zip(scene.circles, ~inside(centres, head)):
            if out_:
                out.append(Defect("outside-head", c.name, float(distance_to(np.array([c.center]), head)[0])))
        notch = chin_notch(face, head)
        if notch > 0.05:
            out.append(Defect("chin-notch", "contour", notch))
    for c in scene.circles:
        if c.clip is None:
            continue
        opening = sample(c.clip)
        centre = np.array([c.center])
        if not inside(centre, opening)[0]:
            out.append(Defect("pupil-outside", c.name, float(distance_to(centre, opening)[0])))
    return out


def chin_notch(face: ExpressedFace, head: np.ndarray) -> float:
    """How far the outline dips below the chin point on both sides of it (mm; 0 for a rounded chin)."""
    gn = np.array(face.point("gn"))
    left, right = face.point("pg_l")[0], face.point("pg_r")[0]
    near = head[(head[:, 0] > right) & (head[:, 0] < left) & (head[:, 1] > gn[1] - 15.0)]
    lower_l = near[near[:, 0] > gn[0] + 0.5, 1]
    lower_r = near[near[:, 0] < gn[0] - 0.5, 1]
    if not len(lower_l) or not len(lower_r):
        return 0.0
    return float(max(0.0, min(lower_l.max(), lower_r.max()) - gn[1]))


# --- the report --------------------------------------------------------------------------------

def survey(count: int, seed: int, fixed: ExpressionSpec | None = None, population: str | None = None,
           asymmetry: float = 0.0) -> list[tuple[Request, list[Defect]]]:
    rng = np.random.default_rng(seed)
    pop = population or anthropometry().default_population
    out = []
    for k in range(count):
        request = random_request(rng) if fixed is None else Request(k, pop, asymmetry, fixed)
        out.append((request, defects(*draw(request))))
    return out


def _units(text: str | None) -> dict[int, float] | None:
    if not text:
        return None
    letters = emotion_catalogue().letters
    out = {}
    for item in text.split(","):
        au, _, v = item.partition(":")
        out[int(au)] = letters[v] if v in letters else float(v) / 100.0
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--count", type=int, default=2000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--worst", type=int, default=10)
    parser.add_argument("--emotion")
    parser.add_argument("--intensity", type=float, default=100.0)
    parser.add_argument("--blend", help="emotion:weight,...")
    parser.add_argument("--aus", help="au:letter-or-percent,...")
    parser.add_argument("--ruleset", default="refined")
    parser.add_argument("--population")
    parser.add_argument("--asymmetry", type=float, default=0.0)
    args = parser.parse_args()
    fixed = None
    if args.emotion or args.blend or args.aus:
        blend = {e: float(w) for e, _, w in (i.partition(":") for i in args.blend.split(","))} if args.blend else None
        try:
            fixed = ExpressionSpec(args.emotion or "neutral", args.intensity, None, blend, _units(args.aus),
                                   args.ruleset)
        except ValueError as exc:  # an unknown emotion or unit: the model's own message, without a traceback
            parser.error(str(exc))
    results = survey(args.count, args.seed, fixed, args.population, args.asymmetry)
    bad = [(r, d) for r, d in results if d]
    what = "random faces" if fixed is None else f"seeds 0-{args.count - 1} of that face"
    print(f"{len(bad)} of {args.count} {what} have a defect" + (f" (random seed {args.seed})" if fixed is None else ""))
    for kind in KINDS:
        faces = [(r, [x for x in d if x.kind == kind]) for r, d in results]
        faces = [(r, d) for r, d in faces if d]
        print(f"  {kind}: {len(faces)} faces")
    items = sorted(((x, r) for r, d in bad for x in d), key=lambda p: (KINDS.index(p[0].kind), -p[0].amount))
    counts: dict[str, int] = {}
    for d, _ in items:
        counts[d.what] = counts.get(d.what, 0) + 1
    if counts:
        top = sorted(counts.items(), key=lambda p: -p[1])[:12]
        print("most frequent: " + ", ".join(f"{w} ({n})" for w, n in top))
    if items:
        print("worst cases:")
    for d, r in items[: args.worst]:
        unit = "crossing points" if "crossing" in d.kind else "mm"
        print(f"  {d.kind} {d.what} ({d.amount:.2f} {unit}): {r.command()}")


if __name__ == "__main__":
    main()
