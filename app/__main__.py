"""Command line: python -m app {serve,face,animate,forms,analyse,openapi} (also installed as `facestim`).

    python -m app serve                          # the HTTP service, settings from FACESTIM_* variables
    python -m app face --emotion anger --intensity 60 --seed 7 -o anger.png
    python -m app animate --from anger --to happiness --seed 7 -o turn.gif   # or --series openface.csv
    python -m app forms spec.json -o forms.zip   # or -o a folder
    python -m app analyse --spec spec.json --answers answers.csv --format csv -o tables/
    python -m app openapi -o openapi.yaml        # write (or --check) the schema file

`face` takes the HTTP API's parameters as options and goes through the same parsing, so a
command and a URL with the same parameters give the same bytes; so does `animate`, with GET
/v1/animations' parameters, or with `--series FILE` (the body) those of the POST. Errors go
to stderr with exit status 2.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from urllib.parse import urlencode

from app.api.form_params import TABLES as ANALYSIS_TABLES
from app.api.problems import Problem
from app.config import LOG_LEVELS
from app.errors import DataError, InputError


class Progress:
    """A text progress bar on stderr: `images  12/31 [#######.........]  39%`."""

    def __init__(self, total: int, label: str = "images", width: int = 30, stream=None) -> None:
        self.total, self.label, self.width, self.done = max(total, 1), label, width, 0
        self.stream = stream or sys.stderr
        self._shown = -1

    def step(self) -> None:
        self.done += 1
        percent = 100 * self.done // self.total
        if percent != self._shown or self.done == self.total:
            filled = self.width * self.done // self.total
            bar = "#" * filled + "." * (self.width - filled)
            self.stream.write(f"\r{self.label} {self.done:>5}/{self.total} [{bar}] {percent:3d}%")
            self.stream.flush()
            self._shown = percent

    def close(self) -> None:
        self.stream.write("\n")
        self.stream.flush()


def _face_options() -> tuple[str, ...]:
    from app.api.face_params import face_params

    return tuple(face_params())


def _help(name: str, *tables: Callable[[], dict]) -> str:
    """An option's help: what the HTTP parameter of that name allows (% escaped for argparse)."""
    allowed = next((t()[name].allowed for t in tables if name in t()), "")
    if len(allowed) > 200:  # a list of every population: the start of it, the rest in the error or the API
        allowed = allowed[:allowed.rfind(",", 0, 160)] + ", ..."
    return allowed.replace("%", "%%")


def cmd_serve(args: argparse.Namespace) -> int:
    from app.api.server import ModelNotReady, PortInUse, ServeOptions, serve
    from app.config import settings
    from app.secret import SecretError

    config = settings()
    workers = config.workers if args.workers is None else args.workers
    if workers > 1:  # one /metrics for all workers: see app/api/metrics.py
        from app.api.metrics import share_between_workers

        share_between_workers(config.data_dir)
    try:
        # uvicorn's own access log stays off: FACESTIM_ACCESS_LOG turns on the JSON one (app/api/access_log.py)
        serve(ServeOptions(args.host or config.host, args.port or config.port, workers,
                           args.log_level or config.log_level,
                           keep_alive_s=config.keep_alive_s, header_timeout_s=config.header_timeout_s,
                           body_timeout_s=config.body_timeout_s, max_header_bytes=config.max_header_bytes))
    except (ModelNotReady, PortInUse, SecretError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    return 0


def _in_range(low: int, high: int) -> Callable[[str], int]:
    """An argparse type: an integer low..high (argparse names the option when it is not)."""
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not an integer; allowed: {low}..{high}") from None
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(f"{value} is out of range; allowed: {low}..{high}")
        return value
    return parse


def _age_bins(text: str) -> list[int]:
    try:
        return [int(b) for b in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}; allowed: whole numbers separated by commas, "
                                         "such as 25,55") from None


FACE_EXTENSIONS = {".svg": "svg", ".png": "png", ".json": "json"}


def _extension_format(output: str, extensions: dict[str, str], given: str | None) -> str | None:
    """The format an output file's extension names; None where it names none but --format is given;
    else a ValueError (a .jpg would otherwise be written as SVG under that name)."""
    ext = Path(output).suffix.lower()
    if ext in extensions:
        return extensions[ext]
    if given is not None:
        return None
    raise ValueError(f"-o {output}: the format comes from the extension, and {ext or 'no extension'} "
                     f"names none; allowed: {', '.join(extensions)}, or --format")


def cmd_face(args: argparse.Namespace) -> int:
    from app import pipeline
    from app.api.face_params import face_from_pairs

    pairs = [(name, str(getattr(args, name))) for name in _face_options() if getattr(args, name) is not None]
    fmt = None if args.output == "-" else _extension_format(args.output, FACE_EXTENSIONS, args.format)
    request = face_from_pairs(pairs, fmt)
    content = pipeline.render(request)
    if args.output == "-":
        sys.stdout.buffer.write(content)
    else:
        Path(args.output).write_bytes(content)
        print(f"{args.output}: {len(content)} bytes, key {request.key}", file=sys.stderr)
    return 0


ANIMATION_EXTENSIONS = {".svg": "svg", ".apng": "apng", ".png": "apng", ".webp": "webp", ".gif": "gif",
                        ".json": "json"}


def _animate_options() -> tuple[str, ...]:
    from app.api.animation_params import get_params, post_params

    return tuple(dict.fromkeys([*get_params(), *post_params()]))


def _animation_request(args: argparse.Namespace):
    from app.api.animation_params import get_params, parse_animation, parse_series_animation, post_params

    allowed = post_params() if args.series else get_params()
    if args.format is None:
        args.format = _extension_format(args.output, ANIMATION_EXTENSIONS, None)
    pairs = []
    for name in _animate_options():
        if getattr(args, name) is None:
            continue
        if name not in allowed:
            raise ValueError(f"--{name.replace('_', '-')} does not apply {'with' if args.series else 'without'} "
                             "--series")
        pairs.append((name, str(getattr(args, name))))
    query = urlencode(pairs)
    if args.series is None:
        return parse_animation(query)
    body = sys.stdin.buffer.read() if args.series == "-" else Path(args.series).read_bytes()
    return parse_series_animation(query, body, Path(args.series).suffix.lower() == ".json" or None)


def cmd_animate(args: argparse.Namespace) -> int:
    from app.motion.compose import compose
    from app.motion.request import SeriesMotion

    request = _animation_request(args)
    output = Path(args.output)
    drawn = compose(request)
    output.write_bytes(drawn.content)
    if request.format == "sheet":  # the atlas beside it, naming the written sheet
        atlas = json.loads(compose(request.with_format("atlas")).content)
        atlas["meta"]["image"] = output.name
        output.with_suffix(".json").write_text(json.dumps(atlas, ensure_ascii=False) + "\n", encoding="utf-8")
    ignored = request.motion.series.report["ignored_units"] if isinstance(request.motion, SeriesMotion) else []
    note = f"; ignored units: {', '.join(ignored)}" if ignored else ""
    print(f"{output}: {len(drawn.content)} bytes, {request.timing.frame_count} frames, key {drawn.key}{note}",
          file=sys.stderr)
    return 0


def _read_spec(path: str | None):
    from app.api.form_params import form_spec

    text = b"{}" if path is None else (sys.stdin.buffer.read() if path == "-" else Path(path).read_bytes())
    return form_spec(text)


def _counting(render: Callable[[dict, str], bytes], progress: Progress) -> Callable[[dict, str], bytes]:
    def counted(params: dict, fmt: str) -> bytes:
        data = render(params, fmt)
        progress.step()
        return data
    return counted


def _addresses(stimuli: str):
    """The command line's addresses: the configured public URL, or the address `serve` would use."""
    from app.addresses import OpaqueAddresses, ReadableAddresses
    from app.config import settings
    from app.secret import load_secret
    from app.stimuli import Tokens

    config = settings()
    root = config.public_url or f"http://{config.host}:{config.port}"
    if stimuli == "readable":
        return ReadableAddresses(root)
    return OpaqueAddresses(root, Tokens(load_secret(config.secret, Path(config.data_dir))))


def cmd_forms(args: argparse.Namespace) -> int:
    from app.forms import build_form_set, stream_zip
    from app.forms.exports import bundle_members
    from app.pipeline import image_key, render_image

    spec = _read_spec(args.spec)
    form_set = build_form_set(spec, image_key)
    formats = tuple(args.images.split(",")) if args.images else (spec.image_format,)
    addresses = _addresses(args.stimuli)
    progress = Progress(len({i.key for i in form_set.items()}) * len(formats))
    render = _counting(render_image, progress)
    out = Path(args.output)
    if out.suffix.lower() == ".zip":
        with open(out, "wb") as f:
            f.writelines(stream_zip(form_set, render, addresses, formats))
    else:
        # The same files as the ZIP, written one by one into the folder tree.
        for name, data in bundle_members(form_set, render, formats, addresses, []):
            path = out / name
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_bytes(data)
    progress.close()
    print(f"{out}: {len(form_set.versions)} versions, set key {form_set.key}", file=sys.stderr)
    return 0


def cmd_analyse(args: argparse.Namespace) -> int:
    from app.api.form_params import analysis_request
    from app.forms import analyse, build_form_set
    from app.pipeline import image_key

    spec = _read_spec(args.spec).model_dump(mode="json")
    answers = Path(args.answers).read_text(encoding="utf-8-sig")
    bins = args.age_bins
    request = analysis_request(json.dumps({"spec": spec, "answers": answers, "age_bins": bins}).encode())
    result = analyse(request.answers, build_form_set(request.spec, image_key), request.age_bins,
                     include_repeats=not args.exclude_repeats)
    if args.format == "json":
        text = json.dumps(result.to_dict(), indent=2, ensure_ascii=False) + "\n"
        return _write_text(text, args.output)
    tables = result.to_csv()
    if args.output != "-" and (Path(args.output).is_dir() or not Path(args.output).suffix):
        Path(args.output).mkdir(parents=True, exist_ok=True)
        for name, text in tables.items():
            (Path(args.output) / name).write_text(text, encoding="utf-8")
        return 0
    return _write_text(tables[f"{args.table}.csv"], args.output)


def _write_text(text: str, output: str) -> int:
    if output == "-":
        sys.stdout.write(text)
    else:
        Path(output).write_text(text, encoding="utf-8")
    return 0


def cmd_openapi(args: argparse.Namespace) -> int:
    from app.api.openapi import yaml_text

    text = yaml_text()
    path = Path(args.output)
    if args.check:
        if not path.exists() or path.read_text(encoding="utf-8") != text:
            print(f"{path} differs from the service's schema; run: python -m app openapi -o {path}", file=sys.stderr)
            return 1
        return 0
    path.write_text(text, encoding="utf-8")
    return 0


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="facestim", description="Line-drawing emotion faces: service and tools.")
    sub = p.add_subparsers(dest="command", required=True)

    serve = sub.add_parser("serve", help="run the HTTP service (settings from FACESTIM_* variables)")
    serve.add_argument("--host")
    serve.add_argument("--port", type=_in_range(1, 65535))
    serve.add_argument("--workers", type=_in_range(1, 64))
    serve.add_argument("--log-level", choices=LOG_LEVELS)
    serve.set_defaults(run=cmd_serve)

    face = sub.add_parser("face", help="render one face, with the HTTP API's parameters as options")
    from app.api.animation_params import get_params, post_params
    from app.api.face_params import face_params

    for name in _face_options():
        face.add_argument("--" + name.replace("_", "-"), dest=name, help=_help(name, face_params))
    face.add_argument("-o", "--output", default="-", help="file (format from its extension) or - for stdout")
    face.set_defaults(run=cmd_face)

    animate = sub.add_parser("animate", help="write an animation (expression, transition or AU series) to a file")
    for name in _animate_options():
        animate.add_argument("--" + name.replace("_", "-"), dest=name, help=_help(name, get_params, post_params))
    animate.add_argument("--series", help="an action-unit series (OpenFace or py-feat CSV, or the long form as CSV "
                         "or .json; - for stdin) to drive the face with; then the options are POST's")
    animate.add_argument("-o", "--output", required=True, help="file (format from its extension: .svg .apng .png "
                         ".webp .gif .json); --format sheet also writes its atlas as .json")
    animate.set_defaults(run=cmd_animate)

    forms = sub.add_parser("forms", help="write a form set with its images to a folder or a .zip")
    forms.add_argument("spec", nargs="?", help="FormSpec JSON file, - for stdin (default: the study's design)")
    forms.add_argument("-o", "--output", required=True, help="a .zip file or a folder")
    forms.add_argument("--images", help="png, svg or png,svg (default: the spec's image_format)")
    forms.add_argument("--stimuli", choices=("opaque", "readable"), default="opaque",
                       help="opaque image names and URLs, no answers in the participant's files (default), or "
                            "readable ones; URLs start at FACESTIM_PUBLIC_URL")
    forms.set_defaults(run=cmd_forms)

    analyse = sub.add_parser("analyse", aliases=["analyze"], help="analyse answers to a form set")
    analyse.add_argument("--spec", help="FormSpec JSON file the forms were made from (default: the study's)")
    analyse.add_argument("--answers", required=True, help="answers CSV")
    analyse.add_argument("--age-bins", type=_age_bins, default=[25, 55],
                         help="upper edges of the age groups, e.g. 25,55 (the default)")
    analyse.add_argument("--format", choices=("json", "csv"), default="json")
    analyse.add_argument("--table", choices=ANALYSIS_TABLES, default="recognition",
                         help="the CSV table for a file or stdout (default: recognition)")
    analyse.add_argument("--exclude-repeats", action="store_true", help="leave repeated items out of the tables")
    analyse.add_argument("-o", "--output", default="-", help="file, folder (every CSV table) or - for stdout")
    analyse.set_defaults(run=cmd_analyse)

    schema = sub.add_parser("openapi", help="write the OpenAPI document as YAML")
    schema.add_argument("-o", "--output", default="openapi.yaml")
    schema.add_argument("--check", action="store_true", help="exit 1 if the file differs")
    schema.set_defaults(run=cmd_openapi)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    try:
        args = parser().parse_args(argv)
        return args.run(args)
    except DataError as exc:  # the model's own data: no command can run
        print(f"error: the model's data is broken: {exc}", file=sys.stderr)
        return 1
    except Problem as exc:
        for issue in exc.issues or ():
            where = f"{issue.parameter}: " if issue.parameter else ""
            said = "expected" in issue.detail or "allowed:" in issue.detail  # a detail that says it already
            allowed = f" (allowed: {issue.allowed})" if issue.allowed and not said else ""
            print(f"error: {where}{issue.detail}{allowed}", file=sys.stderr)
        if not exc.issues:
            print(f"error: {exc}", file=sys.stderr)
        return 2
    except InputError as exc:
        where = f"{exc.field}: " if exc.field else ""
        allowed = f" (allowed: {exc.allowed})" if exc.allowed and "allowed:" not in str(exc) else ""
        print(f"error: {where}{exc}{allowed}", file=sys.stderr)
        return 2
    except (OSError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
