"""A guess-the-emotion game whose answers stay on the server until the player has answered.

    POST /v1/game/rounds   {"rounds": 10, "intensity": {"min": 40, "max": 100}, "seed": "week-3"}
      -> {"seed": "week-3", "choices": [...], "rounds": [{"round": 1, "stimulus": "/v1/stimuli/<t>.png",
                                                          "answer_token": "<t>"}, ...]}
    POST /v1/game/answers  {"answer_token": "<t>", "choice": "anger"}
      -> {"correct": false, "choice": "anger", "emotion": "disgust", "intensity": 62}

The page a player sees holds only opaque stimulus URLs and opaque answer tokens: nothing in
the page, its URLs or the image bytes names the emotion, so the drawing is the only clue.
An answer token is sealed for the kind "answer", a study's image tokens for "stimulus.png":
the cipher binds the kind, so a stimulus token from a study's export does not open here and
this route cannot be used to score a study's images.

The rounds are drawn from a seed through a keyed function of the server's secret, so that
a player who knows the game's seed (to replay a session) still cannot compute its answers.
The same seed and settings give the same rounds on every worker sharing the secret. Each
round is a new identity, and each round's emotion is drawn on its own, uniformly from the
seven: what a player has seen says nothing of what comes next (shuffled blocks of seven would
give the last emotion of a block away).

The answer route tells what a face showed to whoever holds its token: a player can look an
answer up before choosing, as with any client-side game. The game keeps the answer out of
the player's sight, it does not stop a player who wants to cheat themselves.
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from fastapi import FastAPI, Request
from pydantic import BaseModel, ConfigDict, Field, StrictInt, StrictStr, field_validator, model_validator
from starlette.responses import Response

from app.api.json_body import read_model
from app.api.plain_routes import route
from app.api.problems import Issue, Problem, issue_of
from app.errors import InputError
from app.forms.vocabulary import ANSWER_CHOICES, NEUTRAL, normalize_answer
from app.grammar.seeding import SEED_MAX, Streams
from app.stimuli import MAX_TOKEN_CHARS, InvalidToken, Tokens

MAX_ROUNDS = 50
SIZE_RANGE = (128, 1024)
GAME_ALGORITHM = "facestim.game/2"  # in the keyed seed: a change to how rounds are drawn changes games
_SEED_TEXT = re.compile(r"^[\x20-\x7e]{1,64}$")  # printable ASCII: a seed is typed and shown back
_ID = r"^[A-Za-z0-9][A-Za-z0-9_.:-]{0,63}$"
# What /v1/faces takes as a population (ids, weights, commas); the face builder judges the rest.
MAX_POPULATION_CHARS = 512
_POPULATION = r"^[A-Za-z0-9][A-Za-z0-9_.:,-]*$"
NO_STORE = "no-store"


class IntensityRange(BaseModel):
    """The difficulty: faces are drawn at whole-percent intensities in [min, max]."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True)

    min: int = Field(25, ge=0, le=100, description="lowest intensity (percent, 1-100)")
    max: int = Field(100, ge=0, le=100, description="highest intensity (percent, 1-100)")

    @field_validator("min", "max")
    @classmethod
    def _drawn(cls, value: int) -> int:
        # At 0% every emotion is the neutral face, byte for byte: a round would score the face it
        # cannot show. 1% already differs from neutral in every face.
        if value == 0:
            raise ValueError("intensity 0 draws every emotion as the neutral face, which the round would then "
                             "score as that emotion; allowed: 1-100")
        return value

    @model_validator(mode="after")
    def _ordered(self) -> IntensityRange:
        if self.min > self.max:
            raise InputError(f"intensity min {self.min} is above max {self.max}; allowed: min <= max", field="min",
                             value=self.min, allowed=f"min <= max ({self.max})")
        return self


class RoundsRequest(BaseModel):
    """The body of POST /v1/game/rounds; every field is optional."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True)

    rounds: int = Field(10, ge=1, le=MAX_ROUNDS, description="number of rounds")
    intensity: IntensityRange = Field(default_factory=IntensityRange)
    seed: StrictInt | StrictStr | None = Field(
        None, description="replays a game: the same seed and settings give the same rounds on this service "
        "(an integer 0..2^63-1 or 1-64 printable ASCII characters); left out, a new game")
    ruleset: str | None = Field(None, pattern=_ID, description="rule set (see /v1/rulesets)")
    population: str | None = Field(None, min_length=1, max_length=MAX_POPULATION_CHARS, pattern=_POPULATION,
                                   description="population, as /v1/faces takes it: a profile, an age curve or a "
                                   "mixture such as naw-18-25-female:50,hk-chinese-18-35:50 (see /v1/populations)")
    age: int | None = Field(None, ge=0, le=130, description="a year of age, for a population that is an age curve")
    size: int = Field(512, ge=SIZE_RANGE[0], le=SIZE_RANGE[1], description="image size (pixels)")

    @model_validator(mode="after")
    def _seed_shape(self) -> RoundsRequest:
        if isinstance(self.seed, int) and not 0 <= self.seed <= SEED_MAX:
            raise InputError(f"seed {self.seed} is out of range; allowed: an integer 0..{SEED_MAX}", field="seed",
                             value=self.seed, allowed=f"an integer 0..{SEED_MAX}, or 1-64 printable ASCII characters")
        if isinstance(self.seed, str) and not _SEED_TEXT.fullmatch(self.seed):
            raise InputError("seed text must be 1-64 printable ASCII characters", field="seed", value=self.seed,
                             allowed=f"1-64 printable ASCII characters, or an integer 0..{SEED_MAX}")
        return self


class AnswerRequest(BaseModel):
    """The body of POST /v1/game/answers."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True)

    answer_token: str = Field(min_length=1, max_length=MAX_TOKEN_CHARS, pattern=r"^[A-Za-z0-9_-]+$",
                              description="the round's answer_token")
    choice: str = Field(min_length=1, max_length=32, description="the emotion chosen (or a synonym)")


@dataclass(frozen=True)
class Round:
    emotion: str
    intensity: int
    seed: int  # the face's identity


def _order(streams: Streams, count: int) -> list[str]:
    """Each round's emotion drawn on its own, uniformly from the seven choices.

    The player is told each round's answer as it ends, so any schedule a player can learn (shuffled
    blocks of seven, no emotion twice in a row) lets them score rounds without looking: the last of
    a block, or one choice fewer after each round. Independent draws leave the drawing the only clue,
    at the price of a short game not showing every emotion."""
    n = len(ANSWER_CHOICES)
    return [ANSWER_CHOICES[min(int(u * n), n - 1)] for u in streams.uniforms("emotion", count)]


def draw_rounds(request: RoundsRequest, keyed: Callable[[str], str], seed: str) -> list[Round]:
    """The rounds of a game; `keyed` is a secret-keyed function of text (hex out)."""
    low, high = request.intensity.min, request.intensity.max
    settings = f"{GAME_ALGORITHM}|{seed}|{low}|{high}|{request.rounds}"
    streams = Streams(int(keyed(settings)[:16], 16) & SEED_MAX)
    intensities = streams.uniforms("intensity", request.rounds)
    identities = streams.uniforms("identity", request.rounds)
    rounds = []
    for k, emotion in enumerate(_order(streams, request.rounds)):
        # Neutral has no intensity: the default 100 names the one neutral face of an identity.
        intensity = 100 if emotion == NEUTRAL else low + min(math.floor(intensities[k] * (high - low + 1)),
                                                             high - low)
        rounds.append(Round(emotion, intensity, int(identities[k] * 2**32)))
    return rounds


# -- the HTTP side ---------------------------------------------------------------------------

FaceOf = Callable[[dict[str, object]], Any]  # params -> a FaceRequest (app.request.FaceRequest.of)


def _parse(model: type[BaseModel], body: bytes, empty_is: str | None) -> Any:
    return read_model(model, body, empty_is=None if empty_is is None else empty_is.encode())


def _json(doc: dict[str, Any]) -> Response:
    return Response(json.dumps(doc, ensure_ascii=False, separators=(",", ":")).encode("utf-8"),
                    media_type="application/json", headers={"Cache-Control": NO_STORE})


class Game:
    """The two routes' work, given the token sealer and the function that builds face queries."""

    def __init__(self, tokens: Tokens, face_of: FaceOf, stimulus_path: Callable[[Any, int], str],
                 new_seed: Callable[[], str]) -> None:
        self.tokens, self.face_of, self.stimulus_path, self.new_seed = tokens, face_of, stimulus_path, new_seed

    def _face(self, request: RoundsRequest, r: Round) -> Any:
        params: dict[str, object] = {"emotion": r.emotion, "intensity": r.intensity, "seed": r.seed,
                                     "size": request.size, "format": "png"}
        if request.ruleset is not None:
            params["ruleset"] = request.ruleset
        if request.population is not None:
            params["population"] = request.population
        if request.age is not None:
            params["age"] = request.age
        try:
            return self.face_of(params)
        except InputError as exc:  # an unknown rule set or population: the body's fault, named as such
            raise Problem(422, "invalid-body", "Invalid request body", (issue_of(exc),)) from None

    def rounds(self, request: RoundsRequest) -> dict[str, Any]:
        seed = self.new_seed() if request.seed is None else str(request.seed)
        faces = [self._face(request, r) for r in draw_rounds(request, self.tokens.etag, seed)]
        # One sealed length for every round: a long population could push only the rounds with the
        # longer emotion names past a token's padding, and their token length would name them.
        width = max(len(face.query_string()) for face in faces)
        out = [{"round": k, "stimulus": self.stimulus_path(face, width),
                "answer_token": self.tokens.seal("answer", face.query_string(), width)}
               for k, face in enumerate(faces, start=1)]
        return {"seed": seed, "choices": list(ANSWER_CHOICES), "rounds": out}

    def answer(self, request: AnswerRequest, face_from_query: Callable[[str], Any]) -> dict[str, Any]:
        choice = normalize_answer(request.choice)
        if choice is None:
            raise Problem(422, "invalid-body", "Invalid request body",
                          (Issue("choice", f"unknown choice {request.choice!r}", request.choice,
                                 ", ".join(ANSWER_CHOICES) + " (or a synonym)"),))
        try:
            face = face_from_query(self.tokens.open("answer", request.answer_token))
        except InvalidToken:
            raise Problem(422, "invalid-answer-token", "Not an answer token of this service",
                          (Issue("answer_token", "the token is not a game answer token of this service", None,
                                 "an answer_token from POST /v1/game/rounds"),)) from None
        emotion = face.expression.emotion
        return {"correct": choice == emotion, "choice": choice, "emotion": emotion,
                "intensity": None if emotion == NEUTRAL else face.canonical["intensity"]}


def add_game_routes(app: FastAPI, game: Game, face_from_query: Callable[[str], Any]) -> None:
    # Documented by hand (app.web.game_schema), like every route of the service.
    @route(app, "/v1/game/rounds", ("POST",))
    async def rounds(request: Request) -> Response:
        return _json(game.rounds(_parse(RoundsRequest, await request.body(), "{}")))

    @route(app, "/v1/game/answers", ("POST",))
    async def answers(request: Request) -> Response:
        return _json(game.answer(_parse(AnswerRequest, await request.body(), None), face_from_query))
