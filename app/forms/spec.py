"""The validated description of a set of randomized forms, and its content key.

The defaults reproduce the source study's design (section 3.5): the six emotions at 25, 50,
75 and 100 % intensity (24 faces), one neutral face, and the six 75 % faces shown a second
time as a consistency check: 31 faces per form, in 10 randomized versions.
"""

from __future__ import annotations

import hashlib
import json
import re
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from app.errors import InputError
from app.forms.vocabulary import ANSWER_CHOICES, EMOTIONS

IdentityPolicy = Literal["set", "version", "item", "stratified"]
ImageFormat = Literal["png", "svg"]

SEED_MAX = 2**63 - 1
MAX_VERSIONS = 200
MAX_INTENSITIES = 20
MAX_NEUTRAL_ITEMS = 50
MAX_PRACTICE_ITEMS = 20
MAX_POPULATIONS = 16
SIZE_RANGE = (32, 2048)  # the service renders 32..2048 px (app.render.svg SIZE_MIN, SIZE_MAX)
# Part of the hashed payload: a change to how orders or seeds are derived from a spec must
# change the set key, since the same spec would then give different forms.
# 2: the first test item also differs from the last practice item; 3: practice faces have
# identities of their own (app.forms.casting), never a scored face of the set.
ALGORITHM = "facestim.forms/3"

_POPULATION_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]{0,63}$")
_RULESET_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.:-]{0,63}$")
# The readable image URLs' base: an http(s) URL or an absolute path, of URL characters only (no
# spaces, quotes, commas, '?' or '#'); it goes into CSV cells and HTML attributes.
MAX_BASE_URL = 512
# A path must not start with "//": a browser reads "//evil.example/x" as another host's URL.
_BASE_URL_RE = re.compile(r"(https?://[A-Za-z0-9.-]+(:(?P<port>[0-9]{1,5}))?)?(?!//)(/[A-Za-z0-9._~%!$&'()*+;=:@/-]*)?")
PORTS = range(1, 65536)


def _int_in(field: str, value: Any, low: int, high: int) -> int:
    # bool is an int subclass; True as "versions" is a mistake worth reporting. ValueError,
    # not TypeError, throughout: pydantic reports only the former as a validation error.
    if isinstance(value, bool) or not isinstance(value, int):
        raise ValueError(f"{field}={value!r} is not an integer; allowed: an integer {low}..{high}")  # noqa: TRY004
    if not low <= value <= high:
        raise ValueError(f"{field}={value} is out of range; allowed: an integer {low}..{high}")
    return value


def _no_duplicates(field: str, values: list[Any]) -> None:
    seen: set[Any] = set()
    for value in values:
        if value in seen:
            raise ValueError(f"{field} lists {value!r} twice; each value may appear once")
        seen.add(value)


def _emotion_name(field: str, value: Any, allowed: tuple[str, ...]) -> str:
    name = value.strip().casefold() if isinstance(value, str) else value
    if name not in allowed:
        hint = "; neutral faces are set by neutral_items" if name == "neutral" else ""
        raise ValueError(f"{field} has {value!r}; allowed: {', '.join(allowed)}{hint}")
    return name


class FormSpec(BaseModel):
    """What to put in a set of forms, how to order it and how to draw its faces."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True)

    emotions: list[str] = Field(default_factory=lambda: list(EMOTIONS))
    intensities: list[int] = Field(default_factory=lambda: [25, 50, 75, 100])
    neutral_items: int = 1
    repeat_intensity: int | None = 75
    versions: int = 10
    identity: IdentityPolicy = "set"
    populations: list[str] = Field(default_factory=list)
    practice_items: int = 0
    practice_emotions: list[str] = Field(default_factory=lambda: ["neutral"])
    randomization_seed: int = 0
    no_same_emotion_adjacent: bool = True
    repeat_min_distance: int = 2
    size: int = 512
    image_format: ImageFormat = "png"
    ruleset: str | None = None
    base_url: str = "/v1/faces"

    @field_validator("emotions", mode="before")
    @classmethod
    def _check_emotions(cls, value: Any) -> list[str]:
        if not isinstance(value, (list, tuple)) or not value:
            raise ValueError(f"emotions={value!r} must be a non-empty list; allowed: {', '.join(EMOTIONS)}")
        names = [_emotion_name("emotions", v, EMOTIONS) for v in value]
        _no_duplicates("emotions", names)
        # Canonical order, so that listing the same emotions differently is the same design.
        return sorted(names, key=EMOTIONS.index)

    @field_validator("intensities", mode="before")
    @classmethod
    def _check_intensities(cls, value: Any) -> list[int]:
        if not isinstance(value, (list, tuple)) or not value:
            raise ValueError(f"intensities={value!r} must be a non-empty list of integers 1..100")
        if len(value) > MAX_INTENSITIES:
            raise ValueError(f"intensities has {len(value)} values; allowed: at most {MAX_INTENSITIES}")
        levels = [_int_in("intensities", v, 1, 100) for v in value]
        _no_duplicates("intensities", levels)
        return sorted(levels)

    @field_validator("repeat_intensity", mode="before")
    @classmethod
    def _check_repeat_intensity(cls, value: Any) -> int | None:
        if value is None or (value == 0 and not isinstance(value, bool)):
            return None  # 0 and null both mean "no repeated items"
        return _int_in("repeat_intensity", value, 1, 100)

    @field_validator("neutral_items", "versions", "practice_items", "randomization_seed",
                     "repeat_min_distance", "size", mode="before")
    @classmethod
    def _check_counts(cls, value: Any, info: Any) -> int:
        low, high = {
            "neutral_items": (0, MAX_NEUTRAL_ITEMS),
            "versions": (1, MAX_VERSIONS),
            "practice_items": (0, MAX_PRACTICE_ITEMS),
            "randomization_seed": (0, SEED_MAX),
            "repeat_min_distance": (1, 1000),
            "size": SIZE_RANGE,
        }[info.field_name]
        return _int_in(info.field_name, value, low, high)

    @field_validator("populations", mode="before")
    @classmethod
    def _check_populations(cls, value: Any) -> list[str]:
        if not isinstance(value, (list, tuple)):
            raise ValueError(f"populations={value!r} must be a list of population ids")  # noqa: TRY004
        if len(value) > MAX_POPULATIONS:
            raise ValueError(f"populations has {len(value)} ids; allowed: at most {MAX_POPULATIONS}")
        for v in value:
            if isinstance(v, str) and ("," in v or ":" in v):
                raise ValueError(
                    f"populations has {v!r}, a mixture; a form's population goes into its CSV cells, which hold "
                    "no commas: list the members instead (identity='stratified' cycles through them)"
                )
            if not isinstance(v, str) or not _POPULATION_RE.match(v):
                raise ValueError(
                    f"populations has {v!r}; allowed: 1-64 letters, digits, '_', '-' or '.', "
                    "starting with a letter or digit (e.g. 'naw-18-25-female', '3dfn-8-male', 'kenyan-18-30')"
                )
        _no_duplicates("populations", list(value))
        return list(value)

    @field_validator("practice_emotions", mode="before")
    @classmethod
    def _check_practice_emotions(cls, value: Any) -> list[str]:
        if not isinstance(value, (list, tuple)) or not value:
            raise ValueError(
                f"practice_emotions={value!r} must be a non-empty list; allowed: {', '.join(ANSWER_CHOICES)}"
            )
        return [_emotion_name("practice_emotions", v, ANSWER_CHOICES) for v in value]

    @field_validator("ruleset", mode="before")
    @classmethod
    def _check_ruleset(cls, value: Any) -> str | None:
        if value is None:
            return None
        if not isinstance(value, str) or not _RULESET_RE.match(value):
            raise ValueError(
                f"ruleset={value!r}; allowed: null or 1-64 letters, digits, '_', '-', '.' or ':'"
            )
        return value

    @field_validator("base_url", mode="before")
    @classmethod
    def _check_base_url(cls, value: Any) -> str:
        form = _BASE_URL_RE.fullmatch(value) if isinstance(value, str) and len(value) <= MAX_BASE_URL else None
        if (form is None or not value or value.endswith("/")
                or (form.group("port") is not None and int(form.group("port")) not in PORTS)):
            shown = value if not isinstance(value, str) or len(value) <= 80 else value[:80] + "..."
            raise ValueError(
                f"base_url={shown!r}; allowed: at most {MAX_BASE_URL} characters, an http(s) URL or an absolute "
                "path such as /v1/faces (not //host/...) or https://faces.example.org/v1/faces (a port 1..65535), "
                "of URL characters (no spaces, quotes, commas, '?' or '#') and no trailing '/' (the format is "
                "appended as '.png' or '.svg')"
            )
        return value

    @model_validator(mode="after")
    def _check_combination(self) -> FormSpec:
        if self.repeat_intensity is not None and self.repeat_intensity not in self.intensities:
            raise InputError(
                f"repeat_intensity={self.repeat_intensity} is not among intensities {self.intensities}; "
                "allowed: one of the intensities, or null/0 for no repeated items",
                field="repeat_intensity", value=self.repeat_intensity,
                allowed=f"one of the intensities {self.intensities}, or null/0 for no repeated items")
        if self.identity == "stratified" and not self.populations:
            raise InputError("identity='stratified' needs populations: a non-empty list of population ids",
                             field="populations", value=self.populations, allowed="a non-empty list of population ids")
        if self.identity != "stratified" and len(self.populations) > 1:
            raise InputError(
                f"identity={self.identity!r} draws every face from one population but populations has "
                f"{len(self.populations)}; allowed: at most one, or identity='stratified' to cycle through them",
                field="identity", value=self.identity,
                allowed="'stratified' to cycle through the populations, or at most one population")
        return self

    @property
    def repeats(self) -> bool:
        return self.repeat_intensity is not None

    @property
    def item_count(self) -> int:
        """Items over all versions: what building the set costs (time and memory grow with it)."""
        per_version = (len(self.emotions) * len(self.intensities) + self.neutral_items + self.practice_items
                       + (len(self.emotions) if self.repeats else 0))
        return self.versions * per_version


def canonical_json(value: Any) -> str:
    """One JSON text per value: sorted keys, no whitespace, UTF-8 characters kept."""
    return json.dumps(value, sort_keys=True, separators=(",", ":"), ensure_ascii=False)


def spec_key(spec: FormSpec) -> str:
    """SHA-256 (hex) of the spec with every default filled in, naming the set it builds (where the
    readable URLs point is not part of the design, so base_url is left out)."""
    payload = {"algorithm": ALGORITHM, "spec": spec.model_dump(mode="json", exclude={"base_url"})}
    return hashlib.sha256(canonical_json(payload).encode("utf-8")).hexdigest()
