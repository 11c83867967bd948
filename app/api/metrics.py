"""Prometheus metrics of one service process, and of all its workers together.

    facestim_http_requests_total{route,method,status}      requests answered
    facestim_http_request_duration_seconds{route}          latency, 0.1 ms to 10 s buckets
    facestim_cache_hits_total, _misses_total, _evictions_total, facestim_cache_bytes,
    facestim_cache_entries, facestim_cache_max_bytes        the body cache (app.api.cache stats)
    facestim_renders_total{format}                         faces drawn (svg, png, json manifests)
    facestim_exports_in_flight                              POST /v1/forms requests under way

`route` is a route's template (`/v1/stimuli/{name}`) or "unmatched", never a raw path, so the
number of series stays bounded whatever clients ask for.

Several workers (`python -m app serve` with FACESTIM_WORKERS > 1) share one port, so a
scrape reaches whichever worker the kernel picks: each worker's own numbers would jump
between scrapes. There the service uses prometheus_client's multiprocess mode: before the
workers start, `share_between_workers` empties FACESTIM_DATA_DIR/metrics and names it in
PROMETHEUS_MULTIPROC_DIR; every worker writes its values to memory-mapped files there, and
/metrics answers the sum over workers from any of them. Counters of a worker that died stay
in the sum (totals never go backwards); its gauges are dropped when its replacement starts.
One process (the default, tests, `uvicorn --factory`) keeps its numbers in its own registry
and also reports its CPU, memory and file descriptors (prometheus_client's process
collector, which multiprocess mode cannot aggregate).
"""

from __future__ import annotations

import glob
import os
import shutil
from pathlib import Path
from typing import Any

from prometheus_client import (
    CollectorRegistry,
    Counter,
    Gauge,
    Histogram,
    ProcessCollector,
    disable_created_metrics,
    generate_latest,
)
from prometheus_client import values as prometheus_values
from prometheus_client.exposition import CONTENT_TYPE_PLAIN_0_0_4
from prometheus_client.multiprocess import MultiProcessCollector, mark_process_dead

MULTIPROC_ENV = "PROMETHEUS_MULTIPROC_DIR"
CONTENT_TYPE = CONTENT_TYPE_PLAIN_0_0_4  # the text format every Prometheus version reads
# A cached face takes about 0.2 ms, a cold SVG about 1 ms, a PNG a few ms, a ZIP export
# seconds: roughly three buckets a decade from 0.1 ms to 10 s.
LATENCY_BUCKETS = (0.0001, 0.00025, 0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1.0,
                   2.5, 5.0, 10.0)
METHODS = frozenset({"GET", "HEAD", "POST", "OPTIONS"})
CACHE_COUNTERS = ("hits", "misses", "evictions")
CACHE_GAUGES = ("bytes", "entries", "max_bytes")


def share_between_workers(data_dir: str | Path) -> Path:
    """Empty DATA_DIR/metrics and name it in PROMETHEUS_MULTIPROC_DIR, for workers started after this.

    prometheus_client chooses its mode when it is first imported, so this runs in the
    parent before any worker imports it; the files of a previous run are removed so that
    they are not added to this one's.
    """
    path = Path(data_dir).resolve() / "metrics"
    shutil.rmtree(path, ignore_errors=True)
    path.mkdir(parents=True)
    os.environ[MULTIPROC_ENV] = str(path)
    return path


def multiprocess() -> bool:
    """True when this process writes its values to the shared files."""
    return bool(getattr(prometheus_values.ValueClass, "_multiprocess", False))


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def forget_dead_workers(path: str) -> None:
    """Drop the gauges of workers that no longer run (a replacement worker calls this at start)."""
    for name in glob.glob(os.path.join(path, "gauge_live*_*.db")):
        pid = Path(name).stem.rsplit("_", 1)[1]
        if pid.isdigit() and not _pid_alive(int(pid)):
            mark_process_dead(int(pid), path)


class Metrics:
    def __init__(self) -> None:
        disable_created_metrics()  # the *_created series would double the output and nothing reads them
        self.shared = multiprocess()
        self.registry = CollectorRegistry(auto_describe=True)
        r = self.registry
        self.requests = Counter("facestim_http_requests", "HTTP requests answered",
                                ("route", "method", "status"), registry=r)
        self.latency = Histogram("facestim_http_request_duration_seconds",
                                 "Time from the request's arrival to the end of its response body",
                                 ("route",), buckets=LATENCY_BUCKETS, registry=r)
        self.renders = Counter("facestim_renders", "Faces drawn, by format (json: manifests)", ("format",),
                               registry=r)
        self.exports = Gauge("facestim_exports_in_flight", "Form set exports (POST /v1/forms) under way",
                             registry=r, multiprocess_mode="livesum")
        self.cache_counters = {name: Counter(f"facestim_cache_{name}", f"Body cache {name}", registry=r)
                               for name in CACHE_COUNTERS}
        self.cache_gauges = {name: Gauge(f"facestim_cache_{name}", f"Body cache {name.replace('_', ' ')}",
                                         registry=r, multiprocess_mode="livesum") for name in CACHE_GAUGES}
        self._seen = dict.fromkeys(CACHE_COUNTERS, 0)
        self._children: dict[tuple[str, str, int], tuple] = {}
        self._renders: dict[str, Any] = {}
        if self.shared:
            forget_dead_workers(os.environ[MULTIPROC_ENV])
        else:
            ProcessCollector(registry=r)

    def observe(self, route: str | None, method: str, status: int, seconds: float) -> None:
        key = (route or "unmatched", method if method in METHODS else "other", status)
        children = self._children.get(key)
        if children is None:  # .labels() costs more than the increment: look each series up once
            children = (self.requests.labels(key[0], key[1], str(status)), self.latency.labels(key[0]))
            self._children[key] = children
        children[0].inc()
        children[1].observe(seconds)

    def rendered(self, fmt: str) -> None:
        counter = self._renders.get(fmt)
        if counter is None:
            counter = self._renders[fmt] = self.renders.labels(fmt)
        counter.inc()

    def sync_cache(self, stats: dict[str, int]) -> None:
        """Carry the cache's own counts (ByteLRU.stats()) over: counters by their growth, gauges as they are."""
        for name, counter in self.cache_counters.items():
            grown = stats[name] - self._seen[name]
            if grown > 0:
                counter.inc(grown)
                self._seen[name] = stats[name]
        for name, gauge in self.cache_gauges.items():
            if stats[name] != self._seen.get(name):  # a shared gauge is a write to a mapped file: skip no-ops
                gauge.set(stats[name])
                self._seen[name] = stats[name]

    def exposition(self) -> bytes:
        """The text exposition format: this process's registry, or every worker's files summed."""
        if not self.shared:
            return generate_latest(self.registry)
        registry = CollectorRegistry()
        MultiProcessCollector(registry)
        return generate_latest(registry)
