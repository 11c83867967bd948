"""The SVG writer: valid, minimal, stable, and silent about what the face shows."""

from __future__ import annotations

import dataclasses
import re
import xml.etree.ElementTree as ET
from collections import Counter

import numpy as np
import pytest

from app.render.numbers import fixed, fixed_cents, runs_prefix, spell_runs
from app.render.paths import path_points
from app.render.scene import Circle, Scene, Stroke
from app.render.svg import RenderOptions, _spell, crop_box, fixed_mm, render_svg, stroke_reach, view_box
from tests.render_fixtures import EMOTION_WORDS, STRAIGHT, STRAIGHT_FROM, STRAIGHT_TO, face_scene

NS = "{http://www.w3.org/2000/svg}"
ELEMENTS = {"svg", "rect", "g", "path", "circle"}
ATTRIBUTES = {
    "width", "height", "viewBox", "fill", "stroke", "stroke-width", "stroke-linecap",
    "stroke-linejoin", "d", "cx", "cy", "r", "x", "y",
}
# Shortest-form numbers: no leading zeros, no trailing zeros, at most 2 decimals, no "-0".
NUM = r"(?!-0(?![.\d]))-?(?:0|[1-9]\d*)(?:\.\d?[1-9])?"
PAIR = rf"{NUM},{NUM}"
PATH_D = re.compile(rf"M{PAIR}C{PAIR} {PAIR} {PAIR}(?: {PAIR} {PAIR} {PAIR})*")
# Words that would tell a participant what the face shows.
BANNED_WORDS = [*EMOTION_WORDS, "intensity", "seed", "wrinkle", "feature", "contour", "pupil", "brow"]
WIDTH = re.compile(r"(?:0|[1-9]\d*)(?:\.\d{0,2}[1-9])?")


def parse(svg: bytes) -> ET.Element:
    return ET.fromstring(svg)


def paths(root: ET.Element) -> list[ET.Element]:
    return list(root.iter(f"{NS}path"))


def inherited(root: ET.Element, element: ET.Element, name: str) -> str | None:
    """An attribute's value on the element or its nearest ancestor (SVG inheritance)."""
    parents = {child: parent for parent in root.iter() for child in parent}
    node: ET.Element | None = element
    while node is not None:
        if name in node.attrib:
            return node.attrib[name]
        node = parents.get(node)
    return None


def box_of(svg: bytes) -> tuple[float, float, float, float]:
    x, y, w, h = map(float, parse(svg).attrib["viewBox"].split())
    return x, y, w, h


@pytest.fixture(scope="module")
def scene() -> Scene:
    return face_scene(jitter=0.7, seed=11)


@pytest.fixture(scope="module")
def svg(scene: Scene) -> bytes:
    return render_svg(scene, RenderOptions())


def test_only_allowed_elements_and_attributes(svg: bytes) -> None:
    root = parse(svg)
    for element in root.iter():
        assert element.tag.startswith(NS)
        assert element.tag[len(NS):] in ELEMENTS
        assert set(element.attrib) <= ATTRIBUTES, element.attrib
        assert element.text is None and element.tail is None
    for banned in (b"<!--", b"<title", b"<desc", b"<metadata", b"id=", b"class=", b"data-", b"<?xml"):
        assert banned not in svg


def test_path_data_is_strict_m_and_c(svg: bytes) -> None:
    ds = [p.attrib["d"] for p in paths(parse(svg))]
    assert ds
    for d in ds:
        assert PATH_D.fullmatch(d), d


def test_one_path_per_visible_stroke_with_its_width(scene: Scene, svg: bytes) -> None:
    root = parse(svg)
    drawn = paths(root)
    visible = [s for s in scene.strokes if s.width > 0]
    assert len(visible) < len(scene.strokes)  # the fixture has wrinkles at width 0
    assert len(drawn) == len(visible)
    widths = Counter(inherited(root, p, "stroke-width") for p in drawn)
    assert widths == Counter(f"{s.width:g}" for s in visible)
    for w in widths:
        assert WIDTH.fullmatch(w)
    for p in drawn:
        assert inherited(root, p, "fill") == "none"
        assert inherited(root, p, "stroke") == "#000000"
        assert inherited(root, p, "stroke-linecap") == "round"
        assert inherited(root, p, "stroke-linejoin") == "round"


def test_path_data_is_the_rounded_bezier_control_points(scene: Scene, svg: bytes) -> None:
    # The vectorized writer against a plain per-number formatting of the same points.
    points, plan = path_points(scene.strokes)
    expected = Counter()
    for i, stroke in enumerate(scene.strokes):
        if stroke.width <= 0:
            continue
        rows = [f"{fixed_mm(x)},{fixed_mm(y)}" for x, y in points[plan.row_start[i]: plan.row_start[i + 1]]]
        expected["M" + rows[0] + "C" + " ".join(rows[1:])] += 1
    assert Counter(p.attrib["d"] for p in paths(parse(svg))) == expected


def test_straight_stroke(svg: bytes) -> None:
    (x0, y0), (x1, y1) = STRAIGHT_FROM, STRAIGHT_TO
    thirds = [(x0 + (x1 - x0) * k / 3, y0 + (y1 - y0) * k / 3) for k in range(4)]
    pairs = [f"{fixed_mm(x)},{fixed_mm(y)}" for x, y in thirds]
    assert f'd="M{pairs[0]}C{" ".join(pairs[1:])}"'.encode() in svg


def test_nothing_gives_the_stimulus_away(scene: Scene, svg: bytes) -> None:
    names = [s.name for s in scene.strokes] + [c.name for c in scene.circles]
    assert any("anger" in n for n in names)
    lowered = svg.lower()
    for word in [*names, *BANNED_WORDS]:
        assert word.encode() not in lowered, word
    assert STRAIGHT.encode() not in lowered


def test_pupils_are_filled_circles(scene: Scene, svg: bytes) -> None:
    root = parse(svg)
    circles = list(root.iter(f"{NS}circle"))
    assert len(circles) == len(scene.circles) == 2
    for el, c in zip(circles, scene.circles, strict=True):
        assert inherited(root, el, "fill") == "#000000"
        assert (float(el.attrib["cx"]), float(el.attrib["cy"])) == pytest.approx(c.center, abs=0.005)
        assert float(el.attrib["r"]) == pytest.approx(c.radius, abs=0.005)


def test_open_and_invisible_circles(scene: Scene) -> None:
    circles = (
        Circle("ring", (1.0, 2.0), 3.0, filled=False, width=0.5),
        Circle("faded", (1.0, 2.0), 3.0, filled=True, width=0.0),
    )
    root = parse(render_svg(dataclasses.replace(scene, circles=circles)))
    (ring,) = root.iter(f"{NS}circle")
    assert ring.attrib["stroke-width"] == "0.5"
    assert inherited(root, ring, "fill") == "none"


@pytest.mark.parametrize("crop", ["head", "face"])
@pytest.mark.parametrize("padding", [0.0, 0.04, 0.3])
def test_view_box_is_a_square_around_the_crop_box(scene: Scene, crop: str, padding: float) -> None:
    options = RenderOptions(crop=crop, padding=padding)
    x, y, w, h = box_of(render_svg(scene, options))
    assert w == h
    assert (x, y, w) == view_box(scene, options)
    box = crop_box(scene, crop)
    assert x <= box.x0 and y <= box.y0 and x + w >= box.x1 and y + h >= box.y1
    span, reach = max(box.width, box.height), stroke_reach((scene,), options.line_width)
    assert w == pytest.approx(max(span * (1 + 2 * padding), span + 2 * reach), abs=0.02)
    assert x + w / 2 == pytest.approx((box.x0 + box.x1) / 2, abs=0.02)
    assert y + h / 2 == pytest.approx((box.y0 + box.y1) / 2, abs=0.02)


@pytest.mark.parametrize("crop", ["head", "face"])
@pytest.mark.parametrize("line_width", [0.5, 1.0, 4.0])
def test_no_padding_still_holds_every_line_whole(scene: Scene, crop: str, line_width: float) -> None:
    """At padding 0 the box is the paths' own: the ink reaching half a line beyond them stays in."""
    options = RenderOptions(crop=crop, padding=0.0, line_width=line_width)
    x, y, w, h = box_of(render_svg(scene, options))
    box, half = crop_box(scene, crop), 0.5 * line_width * max(s.width for s in scene.strokes)
    assert half > 0 and stroke_reach((scene,), line_width) == pytest.approx(half)
    assert x <= box.x0 - half and y <= box.y0 - half and x + w >= box.x1 + half and y + h >= box.y1 + half


def test_size_sets_only_the_pixel_size(scene: Scene, svg: bytes) -> None:
    other = render_svg(scene, RenderOptions(size=300))
    root = parse(other)
    assert (root.attrib["width"], root.attrib["height"]) == ("300", "300")
    assert other.replace(b'width="300" height="300"', b'width="512" height="512"', 1) == svg


def test_colours_and_background(scene: Scene) -> None:
    coloured = render_svg(scene, RenderOptions(stroke="#1A2B3C", background="#FFEEDD"))
    root = parse(coloured)
    (rect,) = root.iter(f"{NS}rect")
    assert rect.attrib["fill"] == "#ffeedd"
    assert tuple(float(rect.attrib[k]) for k in ("x", "y", "width", "height")) == box_of(coloured)
    assert all(inherited(root, p, "stroke") == "#1a2b3c" for p in paths(root))
    transparent = parse(render_svg(scene, RenderOptions(background=None)))
    assert not list(transparent.iter(f"{NS}rect"))


def test_line_width_scales_and_zero_width_hides(scene: Scene) -> None:
    root = parse(render_svg(scene, RenderOptions(line_width=2.0)))
    widths = Counter(inherited(root, p, "stroke-width") for p in paths(root))
    assert widths == Counter(f"{2 * s.width:g}" for s in scene.strokes if s.width > 0)
    hidden = dataclasses.replace(scene, strokes=tuple(dataclasses.replace(s, width=0.0) for s in scene.strokes),
                                 circles=tuple(dataclasses.replace(c, width=0.0) for c in scene.circles))
    hidden_root = parse(render_svg(hidden))
    assert not paths(hidden_root) and not list(hidden_root.iter(f"{NS}circle"))


def test_tiny_positive_width_is_not_written_as_zero(scene: Scene) -> None:
    faint = tuple(dataclasses.replace(s, width=1e-5) for s in scene.strokes)
    root = parse(render_svg(dataclasses.replace(scene, strokes=faint)))
    assert {inherited(root, p, "stroke-width") for p in paths(root)} == {"0.001"}


def test_same_input_same_bytes(scene: Scene, svg: bytes) -> None:
    copy = dataclasses.replace(
        scene, strokes=tuple(dataclasses.replace(s, points=s.points.copy()) for s in scene.strokes)
    )
    assert render_svg(copy, RenderOptions()) == svg == render_svg(scene)


def test_empty_scene(scene: Scene) -> None:
    empty = dataclasses.replace(scene, strokes=(), circles=())
    root = parse(render_svg(empty))
    assert [el.tag[len(NS):] for el in root.iter()] == ["svg", "rect"]


def test_number_writer_matches_scalar_formatting() -> None:
    rng = np.random.default_rng(5)
    values = np.concatenate([
        rng.uniform(-999.99, 999.99, 2000),
        np.round(rng.uniform(-300, 300, 500), 2),
        np.round(rng.uniform(-50, 50, 500), 1),
        [0.0, -0.0, -0.004, -0.005, 0.005, 0.015, 0.1, -0.1, 10, -100, 999.99, -999.99],
    ])
    text = _spell(values, np.full(values.size, ord(" "), dtype=np.uint8)).decode()
    assert text.split(" ")[1:] == [fixed_mm(v) for v in values]
    for number in text.split(" ")[1:]:
        assert re.fullmatch(NUM, number), number


def test_runs_spelled_in_one_pass_are_each_run_spelled_alone() -> None:
    rng = np.random.default_rng(7)
    for sizes in [(0,), (5,), (0, 3), (4, 0, 6), (1, 1, 0, 0, 9)]:
        runs = [np.round(rng.uniform(-999.99, 999.99, n), 3) for n in sizes]
        prefixes = [rng.choice(np.frombuffer(b" ,CM\x01", np.uint8), n) for n in sizes]
        alone = [_spell(r, p) for r, p in zip(runs, prefixes, strict=True)]
        assert spell_runs(runs, runs_prefix(prefixes)) == alone


def test_cents_writer_is_fixed_as_bytes() -> None:
    rng = np.random.default_rng(6)
    for q in [*range(-30000, 30000), *rng.integers(-10**15, 10**15, 20000).tolist()]:
        assert fixed_cents(q) == fixed(q, 2).encode(), q


@pytest.mark.parametrize("bad", [float("nan"), float("inf"), 1000.0, -1e9])
def test_number_writer_rejects_what_it_cannot_spell(bad: float) -> None:
    with pytest.raises(ValueError):
        _spell(np.array([1.0, bad]), np.zeros(2, dtype=np.uint8))


def test_closed_stroke_returns_to_its_start() -> None:
    ring = Stroke("ring", np.array([[0.0, 0.0], [10.0, 0.0], [5.0, 8.0]]), closed=True)
    scene = face_scene()
    (path,) = paths(parse(render_svg(dataclasses.replace(scene, strokes=(ring,), circles=()))))
    d = path.attrib["d"]
    assert d.startswith("M0,0C") and d.endswith(" 0,0")
    assert len(d[1:].replace("C", " ").split(" ")) == 1 + 3 * 3


@pytest.mark.parametrize(
    "kwargs",
    [
        {"size": 31}, {"size": 2049}, {"stroke": "rainbow"}, {"stroke": "#12345"}, {"background": "#gggggg"},
        {"stroke": None}, {"line_width": -1.0}, {"line_width": 0.0}, {"line_width": 4.5}, {"line_width": float("nan")},
        {"padding": -0.1}, {"padding": 0.6}, {"crop": "body"}, {"size": 512.0}, {"size": True}, {"size": "512"},
    ],
)
def test_invalid_options(kwargs: dict) -> None:
    with pytest.raises(ValueError):
        RenderOptions(**kwargs)


@pytest.mark.parametrize(("kwargs", "normal"), [
    ({"stroke": "BLACK"}, {"stroke": "#000000"}), ({"stroke": "#AbC"}, {"stroke": "#aabbcc"}),
    ({"background": "transparent"}, {"background": None}), ({"line_width": 1.23456}, {"line_width": 1.235}),
    ({"padding": 0.1}, {"padding": 0.1}),
])
def test_options_are_normalized_where_constructed(kwargs: dict, normal: dict) -> None:
    options = RenderOptions(**kwargs)
    assert options == RenderOptions(**normal)
    for name, value in normal.items():
        assert getattr(options, name) == value
