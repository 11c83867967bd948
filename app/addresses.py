"""The two ways an export addresses its faces: opaque (the default for participants) or readable.

* `OpaqueAddresses`: `<root>/v1/stimuli/<token>.<format>`, the token sealing the face's
  canonical query (`app.stimuli`), and bundle files named by a keyed digest of the face's
  key. Same face, same URL and name; nothing in either can be read or recomputed without the
  server secret, so a participant who opens the developer tools or unzips the bundle learns
  nothing but which items show the same image.
* `ReadableAddresses`: the /v1/faces URL with its parameters (the form's `base_url`, made
  absolute with the root when it is a path) and files named by the public key, as before.

`root` is the service's address as participants reach it: FACESTIM_PUBLIC_URL, or the
address of the request that asked for the export.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from urllib.parse import urlsplit

from app.forms.design import FormItem
from app.request import FaceRequest
from app.stimuli import STIMULUS_KINDS, Tokens

STIMULUS_NAME_CHARS = 24  # 96 bits of a keyed digest: unique within any bundle, short enough for any file system


def _is_absolute(url: str) -> bool:
    return bool(urlsplit(url).scheme)


@lru_cache(maxsize=4096)  # an export's items name each face twice (URL and file) in a row
def _request(params: tuple[tuple[str, object], ...], fmt: str) -> FaceRequest:
    return FaceRequest.of(**{**dict(params), "format": fmt})


def face_of(item: FormItem, fmt: str) -> FaceRequest:
    """The face an item shows, in a format."""
    return _request(tuple(sorted(item.params.items())), fmt)


def _key(item: FormItem, fmt: str) -> str:
    """The key of the item's face in a format: in its own format, the key the item holds."""
    return item.key if fmt == item.params.get("format") else face_of(item, fmt).key


@dataclass(frozen=True)
class OpaqueAddresses:
    root: str
    tokens: Tokens
    readable: bool = False

    def url(self, item: FormItem, fmt: str) -> str:
        face = face_of(item, fmt)
        return f"{self.root}/v1/stimuli/{self.tokens.seal(STIMULUS_KINDS[fmt], face.query_string())}.{fmt}"

    def file(self, item: FormItem, fmt: str) -> str:
        return f"images/{fmt}/{self.tokens.etag(_key(item, fmt))[:STIMULUS_NAME_CHARS]}.{fmt}"


@dataclass(frozen=True)
class ReadableAddresses:
    root: str
    readable: bool = True

    def url(self, item: FormItem, fmt: str) -> str:
        path, _, query = item.url.partition("?")
        url = f"{path.rsplit('.', 1)[0]}.{fmt}?{query}"
        return url if _is_absolute(url) else f"{self.root}{url}"

    def file(self, item: FormItem, fmt: str) -> str:
        return f"images/{fmt}/{_key(item, fmt)}.{fmt}"
