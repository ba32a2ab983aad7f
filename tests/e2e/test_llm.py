"""The LLM-guided method against a real HTTP server on 127.0.0.1 started here, serving the
chat-completions route with scripted answers (good, malformed, off-object, 500, slow). These test
the client (retries, timeouts, budget, cache, the key kept out of results), the parser and the
pixel-to-point mapping on real renders; they are not a result (no real model answers here)."""
from __future__ import annotations

import json
import subprocess
import sys
import threading
import time
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path

import numpy as np
import pytest

from a3d_bench.llm.client import ChatClient, Endpoint, LLMConfigError, LLMRequestError
from a3d_bench.llm.parse import Answer, AnswerError, parse_answer
from a3d_bench.llm.prompt import build_prompt

KEY = "sk-test-secret-0123456789"
PARSER_TABLE = [  # answer text -> (image, row, col) or the failure reason (docs/methods.md)
    ("(0, 212, 351)", (0, 212, 351)),
    ("(0, 412, 351)", "out_of_range"),  # the prompt's own example, on a 640x360 view
    ("  (2,10,20)  ", (2, 10, 20)),
    ("[1, 100, 200]", (1, 100, 200)),
    ("{3, 5, 6}", (3, 5, 6)),
    ("1, 2, 3", (1, 2, 3)),
    ('{"image": 1, "row": 30, "col": 40}', (1, 30, 40)),
    ('```json\n{"image": 0, "row": 7, "column": 8}\n```', (0, 7, 8)),
    ("The best point is in the front view: (0, 120, 300).", (0, 120, 300)),
    ("First (0, 1, 2), on reflection (3, 100, 101)", (3, 100, 101)),
    ("(0; 12; 13)", (0, 12, 13)),
    ("I cannot tell.", "unparsable"),
    ("", "unparsable"),
    ("(0, 12)", "unparsable"),
    ("(4, 10, 10)", "bad_image"),
    ("(-1, 10, 10)", "bad_image"),
    ("(0, 360, 10)", "out_of_range"),
    ("(0, 10, 640)", "out_of_range"),
    ("(0, -5, 10)", "out_of_range"),
]


@pytest.mark.parametrize("text,want", PARSER_TABLE)
def test_parser(text, want):
    if isinstance(want, tuple):
        assert parse_answer(text, 4, 360, 640) == Answer(*want)
    else:
        with pytest.raises(AnswerError) as e:
            parse_answer(text, 4, 360, 640)
        assert e.value.reason == want


def test_prompt_is_the_papers_with_each_tasks_description():
    p = build_prompt("screw", "round_table")
    assert "to assemble a round table" in p and "counter-pressure" in p and "(0, 412, 351)" in p
    assert "0 for front, 1 for back, 2 for left, 3 for right" in p
    for task in ("push", "pull", "pickup"):
        assert "{" not in build_prompt(task, "drawer").replace("(0, 412, 351)", "")
    with pytest.raises(ValueError, match="valid: screw, push, pull, pickup"):
        build_prompt("stack", "desk")


class Script:
    """What the server answers, one entry per request: ("answer", text) / ("status", code) /
    ("slow", seconds, text). Requests are recorded."""

    def __init__(self):
        self.queue: list = []
        self.requests: list = []
        self.lock = threading.Lock()


@pytest.fixture()
def server():
    script = Script()

    class Handler(BaseHTTPRequestHandler):
        def log_message(self, *args):
            pass

        def do_POST(self):
            body = json.loads(self.rfile.read(int(self.headers["Content-Length"])))
            with script.lock:
                script.requests.append({"path": self.path, "auth": self.headers.get("Authorization"), "body": body})
                step = script.queue.pop(0) if script.queue else ("status", 503)
            if step[0] == "slow":
                time.sleep(step[1])
                step = ("answer", step[2])
            if step[0] == "status":
                self.send_response(step[1])
                self.send_header("Content-Type", "application/json")
                self.end_headers()
                self.wfile.write(json.dumps({"error": {"message": "scripted failure"}}).encode())
                return
            out = {"id": "x", "object": "chat.completion", "created": 0, "model": body["model"],
                   "choices": [{"index": 0, "finish_reason": "stop",
                                "message": {"role": "assistant", "content": step[1]}}]}
            data = json.dumps(out).encode()
            self.send_response(200)
            self.send_header("Content-Type", "application/json")
            self.send_header("Content-Length", str(len(data)))
            self.end_headers()
            self.wfile.write(data)

    httpd = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
    t = threading.Thread(target=httpd.serve_forever, daemon=True)
    t.start()
    script.url = f"http://127.0.0.1:{httpd.server_address[1]}/v1"
    yield script
    httpd.shutdown()
    httpd.server_close()


def _client(server, tmp_path, **kw):
    return ChatClient(Endpoint(server.url, "test-model", KEY), cache_dir=tmp_path / "cache", backoff=0.01, **kw)


MSG = [{"role": "user", "content": [{"type": "text", "text": "hello"}]}]


def test_client_retries_a_500_then_caches_the_answer(server, tmp_path):
    c = _client(server, tmp_path, retries=2)
    server.queue += [("status", 500), ("answer", "(0, 1, 2)")]
    assert c.complete(MSG) == ("(0, 1, 2)", False)
    assert len(server.requests) == 2 and server.requests[0]["path"] == "/v1/chat/completions"
    assert server.requests[0]["auth"] == f"Bearer {KEY}"
    # the same request again: from the cache, the server is not asked (a resumed run does not pay twice)
    assert _client(server, tmp_path).complete(MSG) == ("(0, 1, 2)", True)
    assert len(server.requests) == 2
    cached = list((tmp_path / "cache").glob("*.json"))
    assert len(cached) == 1 and KEY not in cached[0].read_text()
    assert KEY not in json.dumps(c.describe())


def test_client_failures_are_named(server, tmp_path):
    c = _client(server, tmp_path, retries=1, timeout=0.5)
    server.queue += [("slow", 2.0, "late"), ("slow", 2.0, "late")]
    with pytest.raises(LLMRequestError) as e:
        c.complete(MSG)
    assert e.value.reason == "timeout" and c.sent == 2
    server.queue += [("status", 400)]  # a client error is not retried
    with pytest.raises(LLMRequestError) as e:
        _client(server, tmp_path, retries=3).complete([{"role": "user", "content": "other"}])
    assert e.value.reason == "http_error" and "HTTP 400" in str(e.value)
    b = _client(server, tmp_path, retries=5, budget=2)
    server.queue += [("status", 500)] * 5
    with pytest.raises(LLMRequestError) as e:
        b.complete([{"role": "user", "content": "third"}])
    assert e.value.reason == "budget" and b.sent == 2


def test_without_an_endpoint_evaluate_stops_before_the_first_episode(tmp_path, monkeypatch):
    for var in ("A3D_LLM_BASE_URL", "A3D_LLM_MODEL", "A3D_LLM_API_KEY", "OPENAI_API_KEY"):
        monkeypatch.delenv(var, raising=False)
    monkeypatch.setenv("A3D_LLM_CONFIG", str(tmp_path / "none.json"))
    with pytest.raises(LLMConfigError, match="A3D_LLM_BASE_URL, A3D_LLM_MODEL, A3D_LLM_API_KEY"):
        Endpoint.from_environment()
    done = subprocess.run([sys.executable, "-m", "a3d_bench.cli", "evaluate", "--method", "llm", "--task", "screw",
                           "--episodes", "1", "--rounds", "1", "--out", str(tmp_path / "run"), "--quiet"],
                          capture_output=True, text=True)
    assert done.returncode == 2 and "A3D_LLM_BASE_URL" in done.stderr, done.stderr[-1500:]
    assert not (tmp_path / "run").exists()


def test_llm_episode_end_to_end_against_the_local_server(server, tmp_path, monkeypatch):
    """One screw episode, three attempts: an off-object pixel, a malformed answer, then a pixel
    on the base; the results and the Rerun recording hold the images, answers and mapped point.
    The cache is off here: an invalid attempt moves nothing, so the next request is identical to
    the last and a cached run would repeat its answer (as a deterministic model would)."""
    from a3d_bench.eval.runner import EvalConfig, evaluate, make_env
    from a3d_bench.eval.protocol import episode_seed
    from a3d_bench.llm.views import ViewCameras, pixel_to_point

    seed = episode_seed(0, 0, 0)
    env = make_env("screw", "train")
    try:
        u = env.unwrapped
        obs, _ = env.reset(seed=seed)
        views = ViewCameras(640, 360).render(u)
        base = int(u.active.base.per_scene_id[0])
        on = np.argwhere(views[0].segmentation == base)
        r, c = (int(v) for v in on[len(on) // 2])
        i, dist = pixel_to_point(views[0], r, c, obs.base_points, 0.02)
        assert i is not None and dist < 0.02
        sky = np.argwhere(~np.isfinite(views[1].position[..., 0]))
        r_off, c_off = (int(v) for v in sky[0])
        assert pixel_to_point(views[1], r_off, c_off, obs.base_points, 0.02)[0] is None
    finally:
        env.close()
    server.queue += [("answer", f"({1}, {r_off}, {c_off})"), ("answer", "the base, near the leg"),
                     ("answer", f"Answer: (0, {r}, {c})")]
    monkeypatch.setenv("A3D_LLM_BASE_URL", server.url)
    monkeypatch.setenv("A3D_LLM_MODEL", "test-model")
    monkeypatch.setenv("A3D_LLM_API_KEY", KEY)
    rrd = tmp_path / "llm.rrd"
    res = evaluate(EvalConfig("screw", "llm", episodes=1, rounds=1, method_kwargs={"cache": ""}),
                   out=tmp_path / "run", rerun=rrd, progress=False)
    attempts = res["attempts"] if isinstance(res["attempts"], list) else res["attempts"].to_dict("records")
    reasons = [a["reason"] for a in attempts]
    assert reasons[:2] == ["off_object", "unparsable"] and reasons[2] not in ("off_object", "unparsable"), reasons
    p_sp = np.asarray(attempts[2]["p_sp"])
    # the support point is the base point nearest to what the answered pixel shows (the attempt's own
    # cloud: a new observation is sampled per attempt, so it is not the cloud point found above)
    assert np.linalg.norm(p_sp - views[0].position[r, c]) < 0.02
    # the requests carried the paper's prompt and the four views; nothing stored holds the key
    content = server.requests[0]["body"]["messages"][0]["content"]
    assert "desk" in content[0]["text"] and sum(part["type"] == "image_url" for part in content) == 4
    for f in (tmp_path / "run").rglob("*"):
        if f.is_file():
            assert KEY.encode() not in f.read_bytes(), f
    assert KEY.encode() not in rrd.read_bytes()
    rerun = Path(sys.executable).with_name("rerun")
    printed = subprocess.run([str(rerun), "rrd", "print", str(rrd)], capture_output=True, text=True,
                             env={"RERUN_ANALYTICS": "0", "PATH": str(rerun.parent)}).stdout
    for entity in ("/views/front", "/views/back", "/views/front/answer", "/llm/answer", "/world/support/point"):
        assert f"- {entity} -" in printed, entity


def test_a_dead_endpoint_is_no_success_rate(tmp_path, monkeypatch):
    """Issue 40 item 4: nothing listening at the endpoint made every attempt `http_error`, exit 0 and a
    "0.0 %" cell; now the run stops with exit 2 naming the endpoint, writes no summary (so `report`
    shows no rate) and keeps no episode (a resume once the endpoint answers runs them for real)."""
    import socket

    with socket.socket() as s:  # a free port on the loopback, closed again: nothing listens there
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    url = f"http://127.0.0.1:{port}/v1"
    monkeypatch.setenv("A3D_LLM_BASE_URL", url)
    monkeypatch.setenv("A3D_LLM_MODEL", "nobody")
    monkeypatch.setenv("A3D_LLM_API_KEY", "sk-test")
    out = tmp_path / "run"
    done = subprocess.run([sys.executable, "-m", "a3d_bench.cli", "evaluate", "--method", "llm", "--task", "screw",
                           "--episodes", "1", "--rounds", "1", "--out", str(out), "--quiet",
                           "--method-arg", "retries=0", "--method-arg", "timeout=2", "--method-arg", "width=64",
                           "--method-arg", "height=64"], capture_output=True, text=True, timeout=600)
    assert done.returncode == 2, done.stdout[-1500:] + done.stderr[-1500:]
    assert url in done.stderr and "http_error" in done.stderr and "no success rate" in done.stderr
    assert not (out / "summary.json").exists() and not list((out / "episodes").glob("*.json"))
    from a3d_bench.results.table import results_table

    assert results_table(tmp_path).empty
