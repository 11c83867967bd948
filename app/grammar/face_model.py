"""The face grammar: the paper's AND-OR graph (section 3.4.1, Figure 3.4) built from data.

`face_grammar.json` gives the structure down to the curves: a root OR over the seven face
types, each an AND of the seven parts, each part an OR over variants chosen by context (the
action units acting: the mouth is open when AU25/26/27 act, the brow lowered when AU4
does...). `curves.csv` gives each curve's control points. This module expands both into
the generic graph of `andor`: every curve an OR over its forms, every form an AND of point
terminals; each emotion's EMFACS variants an OR under its face type; relations (horizontal
edges) from the landmark formulas (which points and measurements place a point) and from
bilateral symmetry.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cached_property, lru_cache
from pathlib import Path

import numpy as np

from app.errors import DataError
from app.grammar.actions import load_spans
from app.grammar.andor import Grammar, ParseGraph
from app.grammar.datafile import read_json, read_rows
from app.grammar.emotions import EmotionCatalogue, emotion_catalogue
from app.grammar.holding import Holding
from app.grammar.landmarks import LandmarkModel, landmark_model, point_index
from app.grammar.norms import DATA_DIR
from app.grammar.relations import Relation, read_relations
from app.grammar.seeding import Streams

CURVE_KINDS = ("feature", "wrinkle", "contour", "pupil")
# Points no curve draws: Table 3.13's, and the helpers relations read (the inner lip's shoulders,
# the swell of the nose line beside the nostril wing, the bow of the side lines between the brows).
AUXILIARY_POINTS = ("n", "se", "tr", "ft_l", "ft_r", "t_l", "t_r", "stq_l", "stq_r", "alw_l", "alw_r",
                    "pisw_l", "pisw_r")
# Helpers that lie on a wrinkle's line: the relations that move the wrinkle move them with it.
WRINKLE_HELPERS = frozenset({"pisw_l", "pisw_r"})


class FaceModelError(DataError):
    """The face grammar data is inconsistent; the message names the file and item."""


@dataclass(frozen=True)
class Curve:
    name: str
    kind: str
    closed: bool
    points: tuple[str, ...]
    index: np.ndarray
    fades_with: tuple[int, ...]
    table: str
    note: str


@dataclass(frozen=True)
class Attachments:
    """Wrinkle points that follow feature points: delta[point] += weight * delta[anchor] * mask."""

    point: np.ndarray
    anchor: np.ndarray
    weight: np.ndarray
    mask: np.ndarray  # (k, 2): 1 where the axis follows, 0 where it does not

    def follow(self, delta: np.ndarray) -> np.ndarray:
        target, source, weight = self._moves
        moves = weight * delta.reshape(-1).take(source)
        return delta + np.bincount(target, weights=moves, minlength=delta.size).reshape(delta.shape)

    @cached_property
    def _moves(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(coordinate moved, coordinate followed, weight) for every (point, axis) the mask lets follow,
        in row order: a masked axis only ever added 0, so leaving it out changes no sum."""
        target = (2 * self.point[:, None] + np.arange(2)).reshape(-1)
        source = (2 * self.anchor[:, None] + np.arange(2)).reshape(-1)
        weight = np.repeat(self.weight, 2)
        on = self.mask.reshape(-1) != 0
        return target[on], source[on], weight[on]


@dataclass
class FaceModel:
    grammar: Grammar
    curves: dict[str, Curve]
    attachments: Attachments
    face_types: tuple[str, ...]
    holding: Holding  # relations that keep the expressed face together (relations.csv)
    _cache: dict = field(default_factory=dict, repr=False)

    def derive(self, face_type: str, variant: str, active_aus: frozenset[int], streams: Streams,
               drawing: tuple[str, ...] = ()) -> ParseGraph:
        """The parse graph of a face."""
        return self.derive_with_curves(face_type, variant, active_aus, streams, drawing)[0]

    def derive_with_curves(self, face_type: str, variant: str, active_aus: frozenset[int],
                           streams: Streams, drawing: tuple[str, ...] = ()) -> tuple[ParseGraph, list[Curve]]:
        """The parse graph and the curves it draws; derivations that draw nothing at random are cached.

        `drawing` names the drawing choices of the rule set (rulesets.json), facts "drawing:<name>"
        that part variants may ask for (the refined set's vertical furrows between the brows...).
        """
        key = (face_type, variant, active_aus, drawing)
        cached = self._cache.get(key)
        if cached is not None:
            return cached
        facts = frozenset({f"emotion:{face_type}", *(f"AU{a}" for a in active_aus), *(f"drawing:{d}" for d in drawing)})
        choices = {f"variant:{face_type}": f"variant:{face_type}:{variant}"}
        pg = self.grammar.derive(streams, facts=facts, choices=choices)
        out = (pg, self.curves_of(pg))
        if all(c.how != "chance" for c in pg.choices) and len(self._cache) < 4096:
            self._cache[key] = out
        return out

    def curves_of(self, pg: ParseGraph) -> list[Curve]:
        return [c for c in self.curves.values() if pg.contains(f"curve:{c.name}")]


def load_curves(path: Path, lm: LandmarkModel) -> dict[str, Curve]:
    idx = point_index()
    out: dict[str, Curve] = {}
    for line, row in read_rows(path, ("curve", "kind", "closed", "points", "fades_with", "table", "note")):
        where = f"{path.name} row {line} ({row['curve']})"
        points = tuple(row["points"].split())
        unknown = [p for p in points if p not in idx]
        if unknown:
            raise FaceModelError(f"{where}: unknown point(s) {', '.join(unknown)}")
        if row["kind"] not in CURVE_KINDS:
            raise FaceModelError(f"{where}: kind must be one of {', '.join(CURVE_KINDS)}")
        if row["closed"] not in ("yes", "no"):
            raise FaceModelError(f"{where}: closed must be yes or no")
        if len(points) < (1 if row["kind"] == "pupil" else 2):
            raise FaceModelError(f"{where}: too few points")
        if row["curve"] in out:
            raise FaceModelError(f"{where}: curve {row['curve']} is defined twice")
        try:
            fades = tuple(int(a.removeprefix("AU")) for a in row["fades_with"].split())
        except ValueError:
            raise FaceModelError(f"{where}: fades_with must list action units like 'AU1 AU2', "
                                 f"got {row['fades_with']!r}") from None
        if row["kind"] == "wrinkle" and not fades:
            raise FaceModelError(f"{where}: a wrinkle must name the action units it fades in with")
        out[row["curve"]] = Curve(row["curve"], row["kind"], row["closed"] == "yes", points,
                                  np.array([idx[p] for p in points], dtype=np.intp), fades,
                                  row["table"], row["note"])
    return out


def load_attachments(path: Path, lm: LandmarkModel, curves: Mapping[str, Curve]) -> Attachments:
    idx = point_index()
    wrinkle_points = {p for c in curves.values() if c.kind == "wrinkle" for p in c.points}
    rows: list[tuple[int, int, float, tuple[float, float]]] = []
    for line, row in read_rows(path, ("point", "sides", "anchors", "axes")):
        for sfx in ("_l", "_r") if row["sides"] == "both" else ("",):
            point = row["point"] + sfx
            where = f"{path.name} row {line} ({point})"
            if point not in idx:
                raise FaceModelError(f"{where}: unknown point")
            mask = (float("x" in row["axes"]), float("y" in row["axes"]))
            for item in row["anchors"].split():
                name, _, w = item.partition(":")
                anchor = name + sfx if name + sfx in idx else name
                if anchor not in idx or anchor in wrinkle_points:
                    raise FaceModelError(f"{where}: anchor {name!r} must be a feature point")
                rows.append((idx[point], idx[anchor], float(w), mask))
    return Attachments(np.array([r[0] for r in rows], dtype=np.intp), np.array([r[1] for r in rows], dtype=np.intp),
                       np.array([r[2] for r in rows]), np.array([r[3] for r in rows]))


def _expand_part(part: Mapping, nodes: dict, curves: Mapping[str, Curve], where: str) -> str:
    branches = []
    for v in part["variants"]:
        children = []
        for name in v.get("curves", []):
            if name not in curves:
                raise FaceModelError(f"{where}: variant {v['id']} names unknown curve {name!r}")
            children.append(f"curve:{name}")
        children += [_expand_part(sub, nodes, curves, where) for sub in v.get("parts", [])]
        if not children:
            children = ["empty"]
            nodes["empty"] = {"type": "terminal", "label": "nothing drawn", "value": None}
        nodes[v["id"]] = {"type": "and", "label": v["label"], "children": children}
        branch = {"node": v["id"]}
        if "when" in v:
            branch["when"] = v["when"]
        branches.append(branch)
    nodes[part["id"]] = {"type": "or", "label": part["label"], "children": branches}
    return part["id"]


def _curve_nodes(curves: Mapping[str, Curve], nodes: dict) -> None:
    for c in curves.values():
        form = "disc" if c.kind == "pupil" else ("closed spline" if c.closed else "interpolating spline")
        nodes[f"curve:{c.name}"] = {"type": "or", "label": f"curve {c.name}", "children": [{"node": f"form:{c.name}"}]}
        nodes[f"form:{c.name}"] = {"type": "and", "label": form, "children": [f"pt:{p}" for p in c.points],
                                   "attrs": {"kind": c.kind, "table": c.table}}
        for p in c.points:
            nodes[f"pt:{p}"] = {"type": "terminal", "value": {"point": p}}


def _relations(lm: LandmarkModel, nodes: Mapping, holding: tuple[Relation, ...] = ()) -> list[dict]:
    out = []
    for rule in lm.rules:
        target = f"pt:{rule.point}"
        linked = [f"pt:{r}" for r in lm.refs[rule.point] if f"pt:{r}" in nodes]
        if target in nodes and linked:
            measures = sorted({m for ax in "xy" for m in lm.forms[f"{rule.point}.{ax}"].coef})
            out.append({"name": f"place:{rule.point}", "kind": "distance", "nodes": [target, *linked],
                        "params": {"table": rule.table, "measurements": measures}})
    for rule in lm.rules:
        if rule.side == "l" and f"pt:{rule.point}" in nodes:
            out.append({"name": f"mirror:{rule.base}", "kind": "symmetry",
                        "nodes": [f"pt:{rule.point}", f"pt:{rule.base}_r"], "params": {"axis": "x = 0"}})
    for r in holding:
        params = {"relation": r.name, "moves": r.moves, "axis": "xy"[r.axis], "gap": r.gap, "soft": r.soft,
                  "of": "-".join(r.of[:2]) if r.of else None, "source": r.where}
        out.append({"name": r.grammar_name, "kind": r.kind, "nodes": [f"pt:{p}" for p in r.nodes()],
                    "params": params})
    return out


def build_grammar_dict(spec: Mapping, curves: Mapping[str, Curve], emotions: EmotionCatalogue,
                       lm: LandmarkModel, holding: tuple[Relation, ...] = ()) -> dict:
    nodes: dict[str, dict] = {}
    _curve_nodes(curves, nodes)
    for p in AUXILIARY_POINTS:
        nodes[f"pt:{p}"] = {"type": "terminal", "value": {"point": p}}
    nodes["auxiliary_points"] = {"type": "and", "label": "auxiliary points (paper Table 3.13) and helpers",
                                 "children": [f"pt:{p}" for p in AUXILIARY_POINTS]}
    parts = [_expand_part(p, nodes, curves, "face_grammar.json") for p in spec["parts"]]
    branches = []
    for ft in spec["face_types"]:
        if ft not in emotions.emotions:
            raise FaceModelError(f"face_grammar.json: face type {ft!r} is not an emotion in emotions.json")
        vid = f"variant:{ft}"
        nodes[vid] = {"type": "or", "label": f"{ft}: FACS variant (EMFACS)",
                      "children": [{"node": f"{vid}:{v}"} for v in emotions.emotions[ft].variants]}
        for v in emotions.emotions[ft].variants.values():
            nodes[f"{vid}:{v.id}"] = {"type": "terminal", "value": {"aus": v.aus, "source": v.source}}
        nodes[f"face:{ft}"] = {"type": "and", "label": f"{ft} face", "children": [vid, *parts, "auxiliary_points"]}
        branches.append({"node": f"face:{ft}", "when": {"all": [f"emotion:{ft}"]}})
    nodes["face"] = {"type": "or", "label": "face type", "children": branches}
    return {"name": spec["name"], "description": spec["source"], "root": "face", "nodes": nodes,
            "relations": _relations(lm, nodes, holding)}


def load_face_model(data_dir: Path = DATA_DIR) -> FaceModel:
    lm = landmark_model()
    curves = load_curves(data_dir / "curves.csv", lm)
    spec = read_json(data_dir / "face_grammar.json")
    wrinkle_points = {p for c in curves.values() if c.kind == "wrinkle" for p in c.points} | WRINKLE_HELPERS
    feature_points = {p for c in curves.values() if c.kind != "wrinkle" for p in c.points}
    relations = read_relations(data_dir / "relations.csv", load_spans(data_dir / "spans.csv"), feature_points,
                               wrinkle_points - feature_points)
    grammar = Grammar.from_dict(build_grammar_dict(spec, curves, emotion_catalogue(), lm, tuple(relations)),
                                "face_grammar.json")
    attachments = load_attachments(data_dir / "attachments.csv", lm, curves)
    attached = [(int(p), int(a), float(w), (float(m[0]), float(m[1])))
                for p, a, w, m in zip(attachments.point, attachments.anchor, attachments.weight, attachments.mask)]
    holding = Holding(relations, {p for c in curves.values() for p in c.points}, attached)
    holding.set_outline({p for c in curves.values() if c.kind == "contour" for p in c.points})
    return FaceModel(grammar, curves, attachments, tuple(spec["face_types"]), holding)


@lru_cache(maxsize=1)
def face_model() -> FaceModel:
    return load_face_model()
