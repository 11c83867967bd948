"""What can go wrong running a study, as errors naming the value and what is allowed.

Each is a ValueError subclass with the problem type (`code`) and HTTP status the routes
answer it with, so the store and the flow raise domain errors and only `app.studies.web`
speaks HTTP.
"""

from __future__ import annotations


class StudyError(ValueError):
    status = 409
    code = "study-conflict"
    title = "The study cannot do that now"
    parameter: str | None = None
    value: str | None = None  # the value the problem names, when there is one

    def __init__(self, detail: str, *, allowed: str | None = None, parameter: str | None = None,
                 value: object = None) -> None:
        super().__init__(detail)
        self.allowed = allowed
        if parameter is not None:  # else the class's own (None, or a fixed one)
            self.parameter, self.value = parameter, None if value is None else str(value)


class UnknownStudy(StudyError):
    status, code, title = 404, "unknown-study", "No such study"

    def __init__(self) -> None:
        super().__init__("there is no study with this id (it may have been deleted)",
                         allowed="the id in the link the researcher gave")


class NotAuthorized(StudyError):
    """A missing or wrong token. Says nothing about which part was wrong."""

    status, code, title = 401, "not-authorized", "A valid token is needed"
    parameter = "Authorization"


class StudyClosed(StudyError):
    code, title = "study-closed", "The study is closed"


class StudyFull(StudyError):
    code, title = "study-full", "The study has all its participants"


class TooManySessions(StudyError):
    status, code, title = 429, "too-many-sessions", "Too many new participants at once"

    def __init__(self, detail: str, retry_after: int) -> None:
        super().__init__(detail, allowed="try again after Retry-After seconds")
        self.retry_after = retry_after


class TooManyStudies(TooManySessions):
    code, title = "too-many-studies", "Too many new studies at once"


class WrongStage(StudyError):
    code, title = "wrong-stage", "Not at this step of the study"


class OutOfTurn(StudyError):
    code, title = "out-of-turn", "Not the item being shown"
    parameter = "position"


class AlreadyAnswered(StudyError):
    code, title = "already-answered", "This item was answered already"
    parameter = "answer"


class SessionExpired(StudyError):
    code, title = "session-expired", "The time for this study has run out"


class InvalidAnswer(StudyError):
    status, code, title = 422, "invalid-body", "Invalid request body"


class ModelChanged(StudyError):
    """The service draws other faces than the study was created under: its parameters would show
    later participants other drawings than earlier ones."""

    code, title = "model-changed", "The service draws this study's faces with another model"

    def __init__(self, study: dict, service: dict) -> None:
        super().__init__(
            f"this study was created under facestim {study['package']} (model key {study['model_key']}) and this "
            f"service runs facestim {service['package']} (model key {service['model_key']}): its faces would be "
            "other drawings than its participants were shown",
            allowed=f"a service running facestim {study['package']} with model key {study['model_key']} "
                    "(GET /version answers both)")
        self.value = service["model_key"]
