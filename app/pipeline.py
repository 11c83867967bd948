"""The whole pipeline for one face, for scripts and tests that do not go through HTTP:
seed -> identity -> expression -> scene -> SVG -> PNG."""

from __future__ import annotations

from app.grammar.expression import ExpressedFace, ExpressionSpec, express
from app.grammar.identity import build_identity
from app.render.curves import build_scene
from app.render.png import png_mode, render_png
from app.render.svg import RenderOptions, render_svg


def face(seed: int | str = 0, spec: ExpressionSpec | None = None, population: str | None = None) -> ExpressedFace:
    return express(build_identity(seed, population), spec or ExpressionSpec())


def face_svg(seed: int | str = 0, spec: ExpressionSpec | None = None, options: RenderOptions | None = None,
             population: str | None = None) -> bytes:
    return render_svg(build_scene(face(seed, spec, population)), options or RenderOptions())


def face_png(seed: int | str = 0, spec: ExpressionSpec | None = None, options: RenderOptions | None = None,
             population: str | None = None) -> bytes:
    options = options or RenderOptions()
    return render_png(face_svg(seed, spec, options, population), options.size, png_mode(options))
