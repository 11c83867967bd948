"""What one request costs in-process: its status, body length, CPU time and peak memory growth.

    python scripts/request_cost.py '/v1/animations?emotion=surprise&size=2048&fps=4&duration=1&background=transparent&format=apng'
    python scripts/request_cost.py --post '{"versions":100,"identity":"item"}' '/v1/forms?format=zip'

The app is called through Starlette's TestClient in this process (no socket), with the body cache
off, after a small face and a small animation have loaded the model, so that the numbers are the request's
own: CPU time of the process around the call, and how far the peak resident set (ru_maxrss) rose.
Run one request per process: a peak, once reached, hides any smaller one after it.
"""

from __future__ import annotations

import argparse
import os
import resource
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("path", help="the request's path and query")
    parser.add_argument("--post", metavar="JSON", help="POST this JSON body instead of a GET")
    args = parser.parse_args()
    os.environ.setdefault("FACESTIM_DATA_DIR", tempfile.mkdtemp(prefix="facestim-cost-"))
    from fastapi.testclient import TestClient

    from app.api.app import create_app
    from app.config import Settings

    client = TestClient(create_app(Settings(cache_bytes=0)))
    # The model's data and the renderer loaded first, by a small face (and a small animation).
    client.get("/v1/faces.png?size=64&seed=1")
    client.get("/v1/animations?emotion=surprise&size=64&fps=5&duration=1&format=apng&seed=1")
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    cpu = time.process_time()
    if args.post:
        r = client.post(args.path, content=args.post, headers={"Content-Type": "application/json"})
    else:
        r = client.get(args.path)
    cpu = time.process_time() - cpu
    grown = (resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before) / 1024
    print(f"{r.status_code}, {len(r.content):,} bytes, CPU {cpu:.2f} s, peak memory +{grown:.0f} MB")


if __name__ == "__main__":
    main()
