"""The frame of a character: where its head and face sit, the same for all its expressions.

Every prototype expression of one identity under one rule set is framed alike, so that a
stimulus series shows the character at one size and in one place: the head box holds the
neutral outline and the outline of every prototype that moves it (the dropped jaw of
surprise), and the face box runs from the hairline to below that chin, cheek to cheek. A
face that reaches farther (AU27, units combined by hand, a lip below the chin) widens only
its own frame, when the scene is built. This is model knowledge (which rules move the
outline), so it is computed here, once per identity and rule set, and handed to the scene as
data.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from app.geometry.box import Box, bounds
from app.geometry.splines import bezier_matrix
from app.grammar.actions import rulesets
from app.grammar.expression import head_outlines
from app.grammar.identity import Identity, IdentitySpec, identity_of
from app.grammar.landmarks import point_index
from app.memo import memo

FACE_MARGIN_MM = 6.0


@dataclass(frozen=True)
class Frame:
    head: Box  # the neutral head and every prototype's outline
    face: Box  # hairline to below the chin, cheek to cheek (the "face only" crop before its features)


def _outlines_box(outlines: np.ndarray) -> Box:
    """The box of closed outlines' control points (k, n, 2), all converted in one product.

    A Bezier segment lies inside its control points' hull, so their bounds contain the outlines."""
    n = outlines.shape[1]
    return bounds(np.matmul(bezier_matrix(n, True).reshape(-1, n), outlines).reshape(-1, 2))


def holding_chin(face: Box, outline: np.ndarray) -> Box:
    """The face box `face`, lowered where a drawn head outline (n, 2 control points) reaches below
    its chin (AU27 past the prototypes' jaw, units combined by hand), with the margin the frame
    leaves below a chin: the face crop runs from the brows to below the chin of every face.
    An outline inside the frame leaves the box as it is."""
    y1 = _outlines_box(outline[None]).y1 + 0.5 * FACE_MARGIN_MM
    return face if y1 <= face.y1 else Box(face.x0, face.y0, face.x1, y1)


@memo(maxsize=2048)  # resized with the identities (app.api.app)
def frame_of(spec: IdentitySpec, ruleset_id: str) -> Frame:
    """The frame of the identity a spec names, under a rule set (cached like identities)."""
    return frame_for(identity_of(spec), ruleset_id)


def frame_for(identity: Identity, ruleset_id: str) -> Frame:
    """The frame of any identity (a profile's mean face too), computed afresh."""
    rules = rulesets().rulesets[ruleset_id]
    neutral = identity.neutral
    head = _outlines_box(head_outlines(neutral, rules))
    index = point_index()
    zy = abs(neutral.item(index["zy_l"], 0))
    # From the hairline (the forehead lines of AU1/AU2 belong to the face) to below the chin.
    face = Box(-zy - FACE_MARGIN_MM, neutral.item(index["tr"], 1), zy + FACE_MARGIN_MM,
               head.y1 + 0.5 * FACE_MARGIN_MM)
    return Frame(head, face)
