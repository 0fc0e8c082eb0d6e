"""Results of deterministic jobs, kept by their validated inputs.

A page that drags a slider back and forth, twenty students on one preset, or
a download right after its preview ask for the same job again; the jobs are
pure functions of their validated values, so the answer is kept.  The key is
the job's name and its inputs as canonical JSON (after validation, so two
spellings of one design share an entry).  Entries are dropped least recently
used first once their bytes pass ``max_bytes``.  Concurrent requests for one
key wait for the one computation instead of repeating it.  The server also
keeps each answer under the raw request (``peek``/``put``), so a repeat is
answered without validating or leaving the event loop.
"""

from __future__ import annotations

import json
import threading
from collections import OrderedDict
from collections.abc import Callable
from concurrent.futures import Future
from typing import Any

from ..formats.strict_json import json_ready
from ..outputs import JobResult


def cache_key(job: str, inputs: dict[str, Any]) -> str:
    return job + ":" + json.dumps(json_ready(inputs), sort_keys=True, separators=(",", ":"), allow_nan=False)


def result_size(result: JobResult[Any]) -> int:
    """Bytes an entry holds: its files and about as much again for the report and values."""
    return sum(len(f.data) for f in result.files) + 2 * len(json.dumps(json_ready(result.report), default=str))


class ResultCache:
    def __init__(self, max_bytes: int = 256 * 2**20) -> None:
        self.max_bytes = max_bytes
        self._entries: OrderedDict[str, tuple[JobResult[Any], int]] = OrderedDict()
        self._running: dict[str, Future[JobResult[Any]]] = {}
        self._bytes = 0
        self._lock = threading.Lock()
        self.hits = self.misses = 0

    def get(self, key: str, compute: Callable[[], JobResult[Any]]) -> JobResult[Any]:
        """The result for ``key``, computing it once (errors are raised to every waiter, not kept)."""
        with self._lock:
            if key in self._entries:
                self._entries.move_to_end(key)
                self.hits += 1
                return self._entries[key][0]
            running = self._running.get(key)
            if running is None:
                self.misses += 1
                mine: Future[JobResult[Any]] = Future()
                self._running[key] = mine
        if running is not None:
            return running.result()
        try:
            result = compute()
        except BaseException as exc:
            with self._lock:
                del self._running[key]
            mine.set_exception(exc)
            raise
        with self._lock:
            del self._running[key]
            self._keep(key, result)
        mine.set_result(result)
        return result

    def peek(self, key: str) -> JobResult[Any] | None:
        """The result kept for ``key`` (counted as a hit), or None; never computes."""
        with self._lock:
            entry = self._entries.get(key)
            if entry is None:
                return None
            self._entries.move_to_end(key)
            self.hits += 1
            return entry[0]

    def put(self, key: str, result: JobResult[Any]) -> None:
        """Keep ``result`` under a second key too (its bytes are counted again: an upper bound)."""
        with self._lock:
            if key not in self._entries:
                self._keep(key, result)

    def _keep(self, key: str, result: JobResult[Any]) -> None:
        size = result_size(result)
        if size > self.max_bytes:
            return
        self._entries[key] = (result, size)
        self._bytes += size
        while self._bytes > self.max_bytes:
            _, (_, dropped) = self._entries.popitem(last=False)
            self._bytes -= dropped

    def stats(self) -> dict[str, int]:
        with self._lock:
            return {"entries": len(self._entries), "bytes": self._bytes, "max_bytes": self.max_bytes,
                    "hits": self.hits, "misses": self.misses}
