"""`rebo serve` as a user runs it: a process on loopback that prints its URL, writes nothing, stops on Ctrl-C."""

from __future__ import annotations

import os
import re
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import httpx
import pytest
from typer.testing import CliRunner

from rebo_fold.cli import app as cli_app

ROOT = Path(__file__).resolve().parent.parent

# one request per endpoint, files included, so every job that could write something runs
EVERY_ENDPOINT = [
    ("GET", "/", None), ("GET", "/docs", None), ("GET", "/openapi.json", None), ("GET", "/api/fields", None),
    ("GET", "/api/presets", None), ("GET", "/api/models", None), ("GET", "/vendor/plotly.min.js", None),
    ("POST", "/api/info", {"preset": "juggler"}),
    ("POST", "/api/pattern/files/juggler-outer.png", {"preset": "juggler", "formats": ["svg", "dxf", "fold", "png"]}),
    ("POST", "/api/fold", {"preset": "juggler-inner", "inline": True}),
    ("POST", "/api/fold/mesh", {"cone_angle_deg": 30}),
    ("POST", "/api/preview", {"preset": "juggler"}),
    ("POST", "/api/stiffness/files/force_stroke.png", {"preset": "juggler", "plot": True}),
    ("POST", "/api/design", {"stiffness_N_per_m": 900, "patterns": True}),
    ("POST", "/api/build/files/juggler.zip", {"preset": "juggler"}),
    ("POST", "/api/workspace", {"files": True}),
    ("POST", "/api/info", {"cone_angle_deg": 5}),
]


def snapshot(folder: Path) -> dict[str, tuple[int, int]]:
    return {str(p.relative_to(folder)): (p.stat().st_size, p.stat().st_mtime_ns)
            for p in folder.rglob("*") if p.is_file() and ".git" not in p.parts and ".pytest_cache" not in p.parts}


def start(args: list[str], cwd: Path, env: dict[str, str]) -> tuple[subprocess.Popen, str]:
    proc = subprocess.Popen([sys.executable, "-m", "rebo_fold", "serve", *args], cwd=cwd, env=env,
                            stderr=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    assert proc.stderr is not None
    line = proc.stderr.readline()
    found = re.search(r"at (http://\S+/) ", line)
    assert found, f"no URL printed: {line!r}"
    url = found.group(1)
    deadline = time.monotonic() + 60
    while True:
        try:
            httpx.get(url + "api/fields", timeout=2)
            return proc, url
        except httpx.TransportError:
            assert proc.poll() is None and time.monotonic() < deadline, "the server did not come up"
            time.sleep(0.2)


def stop(proc: subprocess.Popen) -> str:
    proc.send_signal(signal.SIGINT)                      # what Ctrl-C sends
    try:
        _, rest = proc.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        proc.kill()
        raise
    assert proc.returncode == 0, rest
    return rest


def test_serve_answers_every_endpoint_and_writes_nothing_outside_temporary_folders(tmp_path):
    cwd, home, tmp = (tmp_path / name for name in ("cwd", "home", "tmp"))
    for folder in (cwd, home, tmp):
        folder.mkdir()
    env = {k: v for k, v in os.environ.items() if not k.startswith(("XDG_", "MPLCONFIGDIR"))}
    env.update(HOME=str(home), TMPDIR=str(tmp), PYTHONPATH=str(ROOT), PYTHONDONTWRITEBYTECODE="1",
               MPLBACKEND="Agg")
    repo_before = snapshot(ROOT)
    proc, url = start(["--port", "0"], cwd, env)
    try:
        assert url.startswith("http://127.0.0.1:")            # loopback unless told otherwise
        with httpx.Client(base_url=url, timeout=120) as http:
            for method, path, body in EVERY_ENDPOINT:
                reply = http.request(method, path, json=body)
                assert reply.status_code == (422 if body == {"cone_angle_deg": 5} else 200), (path, reply.text[:300])
    finally:
        rest = stop(proc)
    assert "server stopped" in rest
    assert list(cwd.iterdir()) == []
    assert snapshot(ROOT) == repo_before
    assert list(tmp.rglob("*")) == []
    # libraries may keep caches in HOME (matplotlib's font list); nothing else may appear there
    stray = [p for p in home.rglob("*") if p.is_file() and p.relative_to(home).parts[0] not in (".cache", ".config")]
    assert stray == []


def test_a_port_in_use_is_one_line_and_exit_2():
    with socket.socket() as busy:
        busy.bind(("127.0.0.1", 0))
        busy.listen()
        port = busy.getsockname()[1]
        res = CliRunner().invoke(cli_app, ["serve", "--port", str(port)])
    assert res.exit_code == 2
    assert res.output.startswith(f"rebo: error: --port: cannot listen on 127.0.0.1:{port}")
    assert len(res.output.strip().splitlines()) == 1


@pytest.mark.parametrize("args,words", [(["--port", "70000"], "--port: = 70000"),
                                        (["--workers", "0"], "--workers: = 0"),
                                        (["--workers", "33"], "--workers: = 33")])
def test_bad_serve_flags_are_refused(args, words):
    res = CliRunner().invoke(cli_app, ["serve", *args])
    assert res.exit_code == 2 and words in res.output


def test_rebo_help_does_not_load_the_server():
    code = ("import sys; from typer.testing import CliRunner; from rebo_fold.cli import app; "
            "r = CliRunner().invoke(app, ['--help']); assert 'serve' in r.output, r.output; "
            "print(sorted(m for m in ('fastapi', 'uvicorn', 'pydantic', 'plotly') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_a_real_server_refuses_a_foreign_host_and_serves_an_allowed_one(tmp_path):
    env = {**os.environ, "PYTHONPATH": str(ROOT), "MPLBACKEND": "Agg"}
    env.pop("REBO_ALLOWED_HOSTS", None)
    proc, url = start(["--port", "0", "--allow-host", "lab-pc.local"], tmp_path, env)
    try:
        with httpx.Client(base_url=url, timeout=60) as http:
            body = {"preset": "juggler"}
            assert http.post("/api/info", json=body, headers={"Host": "evil.example.com"}).status_code == 421
            assert http.post("/api/info", json=body, headers={"Host": "lab-pc.local:1"}).status_code == 200
            assert http.post("/api/info", json=body, headers={"Origin": "http://evil.example.com"}).status_code == 400
    finally:
        stop(proc)


def four_physics_solves(url: str) -> tuple[dict[int, object], list]:
    """Four physics solves (seconds each) on threads, started: each thread's answer or transport error."""
    import threading

    answers: dict[int, object] = {}

    def physics(i: int) -> None:
        try:
            answers[i] = httpx.post(url + "api/stiffness", json={"model": "physics", "cone_angle_deg": 30 + i},
                                    timeout=120)
        except httpx.TransportError as exc:
            answers[i] = exc

    clients = [threading.Thread(target=physics, args=(i,)) for i in range(4)]
    for client in clients:
        client.start()
    return answers, clients


def sigterm_within_the_grace(proc: subprocess.Popen, clients: list) -> str:
    """SIGTERM to a server started with --grace 1: it exits 0 within the grace plus shutdown; its stderr."""
    sent = time.monotonic()
    proc.send_signal(signal.SIGTERM)
    _, rest = proc.communicate(timeout=60)
    took = time.monotonic() - sent
    for client in clients:
        client.join()
    assert proc.returncode == 0, rest
    assert took < 1 + 8, f"exited {took:.1f} s after SIGTERM with --grace 1"
    return rest


def test_sigterm_refuses_the_queue_abandons_running_jobs_after_the_grace_and_exits_0(tmp_path):
    env = {**os.environ, "PYTHONPATH": str(ROOT), "MPLBACKEND": "Agg"}
    proc, url = start(["--port", "0", "--grace", "1"], tmp_path, env)
    answers, clients = four_physics_solves(url)          # two run (the heavy lane's slots), two wait
    deadline = time.monotonic() + 30
    while httpx.get(url + "api/queue").json()["heavy"]["waiting"] < 2:
        assert time.monotonic() < deadline, "the jobs never queued"
        time.sleep(0.1)
    rest = sigterm_within_the_grace(proc, clients)
    assert re.search(r"abandoning [12] running job\(s\) after 1 s", rest), rest   # unless one finished in 1 s
    replies = [a for a in answers.values() if isinstance(a, httpx.Response)]
    refused = [r for r in replies if r.status_code == 503]
    assert len(refused) == 2 and all("stopping" in r.json()["text"] for r in refused)     # the two queued
    assert all(r.status_code == 200 for r in replies if r not in refused)   # a job done within the grace
    assert all(isinstance(a, httpx.TransportError) for a in answers.values() if a not in replies)


def children(pid: int) -> set[int]:
    found = set()
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid and fields[0] != "Z":
            found.add(int(stat.parent.name))
    return found


def alive(pid: int) -> bool:
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


def test_workers_share_one_port_and_a_sigterm_stops_every_one_within_the_grace(tmp_path):
    """Two workers on --port 0; four physics solves (seconds each) land where the kernel puts them; SIGTERM
    to the parent: each is refused at once (queued), or abandoned after the grace by the worker running it,
    and no worker outlives the parent."""
    env = {**os.environ, "PYTHONPATH": str(ROOT), "MPLBACKEND": "Agg"}
    proc, url = start(["--port", "0", "--workers", "2", "--grace", "1"], tmp_path, env)
    workers = children(proc.pid)
    assert len(workers) == 2
    answers, clients = four_physics_solves(url)
    time.sleep(2.0)                          # every request admitted: running or queued in its worker
    rest = sigterm_within_the_grace(proc, clients)
    assert not any(alive(pid) for pid in workers)
    abandoned = sum(int(n) for n in re.findall(r"abandoning (\d+) running job\(s\) after 1 s", rest))
    lost = [a for a in answers.values() if isinstance(a, httpx.TransportError)]
    replies = [a for a in answers.values() if isinstance(a, httpx.Response)]
    assert abandoned == len(lost) and abandoned >= 1, rest
    assert all(r.status_code == 200 or (r.status_code == 503 and "stopping" in r.json()["text"]) for r in replies)
    assert rest.strip().endswith("rebo: server stopped")


def cpu_s(pid: int) -> float:
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def test_the_workers_share_the_connections(tmp_path):
    """Sixteen clients at once, each on its own connection: both workers compute (on one shared socket the
    first worker to wake took every connection)."""
    from concurrent.futures import ThreadPoolExecutor

    env = {**os.environ, "PYTHONPATH": str(ROOT), "MPLBACKEND": "Agg"}
    proc, url = start(["--port", "0", "--workers", "2"], tmp_path, env)
    try:
        workers = sorted(children(proc.pid))
        before = [cpu_s(pid) for pid in workers]

        def client(k: int) -> None:
            with httpx.Client(base_url=url, timeout=60) as http:
                for i in range(3):
                    http.post("/api/pattern", json={"cone_angle_deg": 30 + 0.01 * k + 1e-4 * i,
                                                    "formats": ["svg"]}).raise_for_status()

        with ThreadPoolExecutor(16) as pool:
            list(pool.map(client, range(16)))
        used = [cpu_s(pid) - b for pid, b in zip(workers, before)]
    finally:
        stop(proc)
    assert min(used) >= 0.05, f"CPU seconds per worker: {used}"


def test_a_worker_that_dies_is_replaced_and_ctrl_c_still_stops_them_all(tmp_path):
    from rebo_fold.server.workers import QUICK_DEATH_S

    env = {**os.environ, "PYTHONPATH": str(ROOT), "MPLBACKEND": "Agg"}
    proc, url = start(["--port", "0", "--workers", "2"], tmp_path, env)
    try:
        first = children(proc.pid)
        time.sleep(QUICK_DEATH_S + 0.5)      # the workers were forked before the server answered: past the window
        killed = min(first)
        os.kill(killed, signal.SIGKILL)
        deadline = time.monotonic() + 30
        while len(children(proc.pid) - {killed}) < 2:
            assert time.monotonic() < deadline, "no worker replaced the one that died"
            time.sleep(0.2)
        now = children(proc.pid)
        for _ in range(10):                  # whichever worker takes them, the server answers
            httpx.post(url + "api/info", json={"preset": "juggler"}, timeout=30).raise_for_status()
    finally:
        rest = stop(proc)
    assert "a server worker ended (signal 9); starting another" in rest
    assert not any(alive(pid) for pid in now)


def test_a_worker_that_cannot_start_stops_the_server_with_exit_1_and_says_why(capfd):
    from rebo_fold.server.workers import hold_port, serve_workers, tcp_socket

    def broken(listen) -> None:
        raise RuntimeError("no app")

    sock = tcp_socket(socket.AF_INET)
    sock.bind(("127.0.0.1", 0))
    with hold_port(sock) as held:
        assert serve_workers(held, 2, broken) == 1
    err = capfd.readouterr().err
    assert "a server worker ended exit 1 as it started; stopping the server" in err
    assert "RuntimeError: no app" in err                      # the worker's own traceback


def test_workers_stop_when_their_parent_is_killed(tmp_path):
    """A parent killed outright (no stop to pass on): its workers are told by the kernel and stop too."""
    env = {**os.environ, "PYTHONPATH": str(ROOT), "MPLBACKEND": "Agg"}
    proc, url = start(["--port", "0", "--workers", "2", "--grace", "1"], tmp_path, env)
    workers = children(proc.pid)
    assert len(workers) == 2
    proc.kill()
    proc.communicate(timeout=30)
    deadline = time.monotonic() + 20
    while any(alive(pid) for pid in workers):
        assert time.monotonic() < deadline, "workers outlived their parent"
        time.sleep(0.2)
    with pytest.raises(httpx.TransportError):
        httpx.get(url + "api/fields", timeout=2)


def rss_mb(pid: int) -> float:
    status = Path(f"/proc/{pid}/status").read_text()
    return int(re.search(r"VmRSS:\s+(\d+)", status).group(1)) / 1024


def test_the_cache_holds_the_server_to_its_memory_cap(tmp_path):
    """New designs until the cache is full and as many again: the process grows by the cap plus a margin."""
    env = {**os.environ, "PYTHONPATH": str(ROOT), "MPLBACKEND": "Agg"}
    cap_mb, margin_mb = 8, 24
    proc, url = start(["--port", "0", "--cache-mb", str(cap_mb)], tmp_path, env)
    try:
        with httpx.Client(base_url=url, timeout=60) as http:
            def new_design(i: int) -> None:
                angle = 28 + 1e-3 * i
                for route, extra in (("pattern", {"formats": ["svg", "dxf", "fold"]}), ("fold/mesh", {}),
                                     ("stiffness", {}), ("info", {})):
                    http.post(f"/api/{route}", json={"cone_angle_deg": angle, **extra}).raise_for_status()

            for i in range(3):                   # every route's imports and first allocations
                new_design(i)
            idle = rss_mb(proc.pid)
            i = 3
            while http.get("/api/cache").json()["bytes"] < 0.8 * cap_mb * 2**20:
                new_design(i)
                i += 1
                assert i < 1000, "the cache never filled"
            for j in range(i, 2 * i):
                new_design(j)
            stats = http.get("/api/cache").json()
            grown = rss_mb(proc.pid) - idle
        assert stats["bytes"] <= cap_mb * 2**20 and stats["max_bytes"] == cap_mb * 2**20
        assert grown < cap_mb + margin_mb, f"RSS grew {grown:.0f} MB over {2 * i} designs with a {cap_mb} MB cache"
    finally:
        stop(proc)
