"""The emotion names of a form and the words respondents use for them.

The answer choices and their order are the source study's (section 3.5): happiness,
sadness, surprise, anger, disgust, fear, neutral. Every export and every table uses this
one order, so a column index means the same emotion everywhere.
"""

from __future__ import annotations

EMOTIONS: tuple[str, ...] = ("happiness", "sadness", "surprise", "anger", "disgust", "fear")
NEUTRAL = "neutral"
ANSWER_CHOICES: tuple[str, ...] = (*EMOTIONS, NEUTRAL)

# Words seen in free-text or differently-labelled answer columns. Portuguese is included
# because the source study's forms were in Portuguese.
_SYNONYMS: dict[str, tuple[str, ...]] = {
    "happiness": ("happy", "happiness", "joy", "joyful", "satisfaction", "alegria", "felicidade", "feliz"),
    "sadness": ("sad", "sadness", "tristeza", "triste"),
    "surprise": ("surprise", "surprised", "surpresa", "surpreso", "surpresa/o"),
    "anger": ("anger", "angry", "rage", "raiva", "irritado"),
    "disgust": ("disgust", "disgusted", "nojo", "aversao", "aversão"),
    "fear": ("fear", "afraid", "scared", "fearful", "medo"),
    "neutral": ("neutral", "neutro", "neutra"),
}
_BY_WORD: dict[str, str] = {word: emotion for emotion, words in _SYNONYMS.items() for word in words}


def normalize_answer(text: str) -> str | None:
    """The canonical emotion a respondent's word names, or None when it names none."""
    return _BY_WORD.get(" ".join(text.split()).casefold())


def choice_index(emotion: str) -> int:
    """The 0-based position of an emotion among the answer choices."""
    return ANSWER_CHOICES.index(emotion)
