"""Load on `rebo serve`: 20 concurrent clients at the pattern and stiffness endpoints, on loopback.

Run: python benchmarks/bench_server.py [--requests 1000] [--clients 20] [--workers 1,2]
Prints throughput, p50/p99 latency and errors per scenario; never asserts.
Goal (issue "web designer"): no errors, p99 under 250 ms for a pattern on a
2-core machine.  Goal (issue "the designer a lab leaves open all day"): cheap
requests unaffected by heavy ones (the "info, while physics runs" row, with
four clients keeping the heavy lane busy), memory bounded (RSS after each row).

Each scenario fires ``--requests`` requests from ``--clients`` clients that
each send one request after another.  "same" asks for one design every time
(the page's repeats, a class on one preset: the cache answers); "distinct"
asks for a new cone angle on every request, so every one is computed.  The
server runs as its own process (``rebo serve``), the clients in this one.
"""

from __future__ import annotations

import argparse
import asyncio
import os
import re
import signal
import statistics
import subprocess
import sys
import time
from pathlib import Path

import httpx
from timing import cpu_s

ROOT = Path(__file__).resolve().parent.parent


PHYSICS = ("/api/stiffness", lambda i: {"model": "physics", "cone_angle_deg": 25 + i * 1e-4})


def scenarios() -> list[tuple[str, str, object, object]]:
    """(name, path, body for request i, background load or None)."""
    rows = [
        ("pattern svg, same design", "/api/pattern", lambda i: {"preset": "juggler", "formats": ["svg"]}),
        ("pattern svg, distinct designs", "/api/pattern",
         lambda i: {"cone_angle_deg": 30 + i * 1e-4, "formats": ["svg"]}),
        ("pattern svg+dxf+fold, distinct", "/api/pattern", lambda i: {"cone_angle_deg": 30 + i * 1e-4}),
        ("stiffness, same design", "/api/stiffness", lambda i: {"preset": "juggler"}),
        ("stiffness, distinct designs", "/api/stiffness", lambda i: {"cone_angle_deg": 30 + i * 1e-4, "tuck_mm": 6}),
        ("info, distinct designs", "/api/info", lambda i: {"cone_angle_deg": 30 + i * 1e-4}),
    ]
    return [(*row, None) for row in rows] + [
        ("info, while physics runs", "/api/info", lambda i: {"cone_angle_deg": 31 + i * 1e-4}, PHYSICS)]


def start_server(workers: int) -> tuple[subprocess.Popen, str]:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    proc = subprocess.Popen([sys.executable, "-m", "rebo_fold", "serve", "--port", "0", "--workers", str(workers)],
                            env=env, stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True)
    assert proc.stderr is not None
    url = re.search(r"at (http://\S+/) ", proc.stderr.readline()).group(1)  # type: ignore[union-attr]
    for _ in range(300):
        try:
            # warm every worker: imports and the first job of each kind
            for _ in range(4 * workers):
                httpx.post(url + "api/pattern", json={"cone_angle_deg": 29, "formats": ["svg"]}, timeout=30)
                httpx.post(url + "api/stiffness", json={"cone_angle_deg": 29, "tuck_mm": 6}, timeout=30)
            return proc, url
        except httpx.TransportError:
            time.sleep(0.2)
    raise RuntimeError("server did not start")


async def post(reader: asyncio.StreamReader, writer: asyncio.StreamWriter, host: str, path: str,
               body: bytes) -> int:
    """One HTTP/1.1 POST on a kept-alive connection; the status code (the reply is read whole)."""
    writer.write(f"POST {path} HTTP/1.1\r\nHost: {host}\r\nContent-Type: application/json\r\n"
                 f"Content-Length: {len(body)}\r\n\r\n".encode() + body)
    await writer.drain()
    head = await reader.readuntil(b"\r\n\r\n")
    lines = head.decode("latin-1").split("\r\n")
    length = next(int(v) for k, _, v in (line.partition(":") for line in lines[1:]) if k.lower() == "content-length")
    await reader.readexactly(length)
    return int(lines[0].split()[1])


async def fire(url: str, path: str, body, requests: int, clients: int, offset: int,
               background=None) -> tuple[list[float], int, float]:
    """``requests`` POSTs from ``clients`` connections, each sending its next request when the last is answered,
    while four more connections keep posting ``background`` (path, body) if given.

    A bare asyncio client, so the client's own cost (httpx takes ~1.5 ms of CPU a request) does not
    crowd the server on a 2-core machine."""
    import json

    host, port = url.split("//")[1].strip("/").split(":")
    latencies: list[float] = []
    errors = 0
    counter = iter(range(requests))

    async def client() -> None:
        nonlocal errors
        reader, writer = await asyncio.open_connection(host, int(port))
        try:
            for i in counter:
                data = json.dumps(body(offset + i)).encode()
                t0 = time.perf_counter()
                try:
                    ok = await post(reader, writer, host, path, data) == 200
                except (OSError, asyncio.IncompleteReadError):
                    ok = False
                    reader, writer = await asyncio.open_connection(host, int(port))
                latencies.append(time.perf_counter() - t0)
                errors += not ok
        finally:
            writer.close()

    done = asyncio.Event()

    async def noise(k: int) -> None:
        reader, writer = await asyncio.open_connection(host, int(port))
        i = 0
        while not done.is_set():
            await post(reader, writer, host, background[0], json.dumps(background[1](offset + 1000 * k + i)).encode())
            i += 1
        writer.close()

    noisy = [asyncio.create_task(noise(k)) for k in range(4 if background else 0)]
    await asyncio.sleep(2.0 if background else 0)            # the heavy jobs running first
    t0 = time.perf_counter()
    await asyncio.gather(*(client() for _ in range(clients)))
    wall = time.perf_counter() - t0
    done.set()
    await asyncio.gather(*noisy)
    return latencies, errors, wall


def server_pids(pid: int) -> list[int]:
    """The server and its worker processes."""
    return [pid] + [int(p) for p in Path(f"/proc/{pid}/task/{pid}/children").read_text().split()]


def rss_mb(pid: int) -> float:
    """Resident memory of the server and its worker processes."""
    return sum(int(re.search(r"VmRSS:\s+(\d+)", Path(f"/proc/{p}/status").read_text()).group(1))  # type: ignore[union-attr]
               for p in server_pids(pid)) / 1024


def percentile(values: list[float], q: float) -> float:
    return statistics.quantiles(values, n=100, method="inclusive")[q - 1] if len(values) > 1 else values[0]


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--requests", type=int, default=1000)
    parser.add_argument("--clients", type=int, default=20)
    parser.add_argument("--workers", default="1,2")
    args = parser.parse_args()
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    print(f"{args.requests} requests per row from {args.clients} concurrent clients, loopback, "
          f"{os.cpu_count()} CPU cores, load average before the run {load} (other work on the machine "
          "shows in the tail)")
    print(f"{'workers':>7}  {'scenario':<32} {'req/s':>7} {'p50 ms':>7} {'p99 ms':>7} {'max ms':>7} {'errors':>6} "
          f"{'RSS MB':>7} {'CPU s/worker':>13}")
    for workers in (int(w) for w in args.workers.split(",")):
        proc, url = start_server(workers)
        try:
            for n, (name, path, body, background) in enumerate(scenarios()):
                pids = server_pids(proc.pid)
                before = [cpu_s(p) for p in pids]
                lat, errors, wall = asyncio.run(fire(url, path, body, args.requests, args.clients,
                                                     offset=(workers * 10 + n) * args.requests, background=background))
                ms = [1000 * x for x in lat]
                used = "/".join(f"{cpu_s(p) - b:.1f}" for p, b in zip(pids, before) if p != proc.pid or workers == 1)
                print(f"{workers:>7}  {name:<32} {len(lat) / wall:7.0f} {percentile(ms, 50):7.1f} "
                      f"{percentile(ms, 99):7.1f} {max(ms):7.1f} {errors:>6} {rss_mb(proc.pid):7.0f} {used:>13}",
                      flush=True)
        finally:
            proc.send_signal(signal.SIGINT)
            proc.wait(timeout=60)


if __name__ == "__main__":
    main()
