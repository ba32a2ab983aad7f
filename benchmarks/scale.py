"""Ray backend throughput against the local one, measured side by side in one run on this machine.

- generation: samples/h with the local backend (1 and 2 worker processes) and with Ray (1 and 2
  actors on a local Ray instance), hybrid sampler, the same dataset each time (same sha256);
- evaluation: episodes/h of one cell with the local backend (one process) and with Ray (1 and 2
  actors), and of the table runner on two cells: local (2 cell processes) vs Ray (2 actors);
- overhead: the round trip of an empty unit through the actor pool (ms per unit);
- where the cores go during each generation run: CPU seconds of the driver, the workers, Ray's
  daemons and idle workers (the "other" share is whatever else runs on the machine).

Wall times include start-up (process spawn or Ray start, env build in every worker), as a user
pays it. Ray's own start (ray.init) is printed separately. Ratios are ray / local at the same
worker count.

    .venv/bin/python benchmarks/scale.py [--task push] [--samples 200] [--episodes 30]
        [--parts overhead,generate,evaluate,table] [--generate-workers 1,2] [--repeats 1]

The figures in docs/results.md ("Scale-out") come from `--samples 1000 --episodes 100` on an idle
machine: at 200 samples the start-up of either backend is a large part of the wall time.
"""
from __future__ import annotations

import argparse
import json
import statistics
import tempfile
import time



def _pid_unit(env, method) -> int:
    """A unit that does nothing but answer: the actors' round trip alone."""
    import os

    return os.getpid()

class CpuMeter:
    """CPU seconds used during a `with` block, per kind of process on this machine: the driver
    (this process), the workers (local worker processes or Ray actors), Ray's daemons (raylet,
    GCS, ...) and Ray's idle workers. Polls every `period` s and keeps each pid's last reading and
    kind, so processes that end inside the block count up to their last poll."""

    def __init__(self, period: float = 0.5):
        import psutil

        self.psutil, self.period, self.seen, self.kind = psutil, period, {}, {}

    @staticmethod
    def classify(name: str, cmd: str) -> str:
        if "EpisodeRunner" in cmd or "multiprocessing.spawn" in cmd or "spawn_main" in cmd:
            return "workers"
        if "ray::IDLE" in cmd or "default_worker.py" in cmd:
            return "ray idle workers"
        if any(k in name or k in cmd for k in ("raylet", "gcs_server", "ray/", "log_monitor", "monitor.py")):
            return "ray daemons"
        return "other"

    def poll(self) -> None:
        me = self.psutil.Process()
        for p in self.psutil.process_iter(["pid", "name", "cmdline", "cpu_times"]):
            try:
                t = p.info["cpu_times"]
                if t is None:
                    continue
                used = t.user + t.system
                # classified at every poll: a prestarted Ray worker ("ray::IDLE") becomes an actor;
                # an exiting process loses its command line, so "other" never replaces a known kind
                kind = "driver" if p.pid == me.pid else self.classify(p.info["name"] or "", " ".join(p.info["cmdline"] or []))
                if kind != "other" or p.pid not in self.kind:
                    self.kind[p.pid] = kind
                self.seen[p.pid] = used
            except (self.psutil.NoSuchProcess, self.psutil.AccessDenied):
                pass

    def __enter__(self) -> "CpuMeter":
        import threading

        self.poll()
        self.start = dict(self.seen)
        self.t0, self._stop = time.perf_counter(), threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()
        return self

    def _run(self) -> None:
        while not self._stop.wait(self.period):
            self.poll()

    def __exit__(self, *exc) -> None:
        self._stop.set()
        self._thread.join()
        self.poll()
        self.wall = time.perf_counter() - self.t0

    def by_kind(self) -> dict[str, float]:
        out: dict[str, float] = {}
        for pid, used in self.seen.items():
            k = self.kind[pid]
            out[k] = out.get(k, 0.0) + used - self.start.get(pid, 0.0)
        return out

    def line(self) -> str:
        parts = [f"{k} {v:.0f} s" for k, v in sorted(self.by_kind().items(), key=lambda kv: -kv[1]) if v >= 0.5]
        return f"CPU over {self.wall:.0f} s wall: " + ", ".join(parts)


def generation(task: str, samples: int, workers: int, backend: str) -> tuple[float, str]:
    from a3d_bench.workflows.generate import GenerateConfig, generate
    from a3d_bench.scale.ray_backend import RayOptions

    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        d = generate(GenerateConfig(task, samples=samples, workers=workers, out=tmp), progress=False,
                     backend=backend, ray_options=RayOptions(workers=workers) if backend == "ray" else None)
        dt = time.perf_counter() - t0
        sha = json.loads((d / "manifest.json").read_text())["sha256"]
    return dt, sha


def evaluation(task: str, episodes: int, workers: int, backend: str) -> float:
    from a3d_bench.eval.runner import EvalConfig, evaluate
    from a3d_bench.scale.ray_backend import RayOptions

    t0 = time.perf_counter()
    evaluate(EvalConfig(task, "heuristic", episodes=episodes, rounds=1), progress=False, backend=backend,
             ray_options=RayOptions(workers=workers) if backend == "ray" else None)
    return time.perf_counter() - t0


def table(task: str, episodes: int, workers: int, backend: str) -> float:
    from a3d_bench.eval.benchmark import BenchmarkConfig, run_benchmark

    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        run_benchmark(BenchmarkConfig(tmp, ("random", "heuristic"), (task,), ("train",), episodes, 1,
                                      workers=workers, backend=backend), progress=False)
        return time.perf_counter() - t0


def overhead_ms(task: str, units: int) -> tuple[float, float]:
    """(ray.init s, ms per empty unit through a 2-actor pool)."""
    import ray

    from a3d_bench.scale.ray_backend import RayOptions, RayPool, RaySession

    opts = RayOptions(workers=2)
    t0 = time.perf_counter()
    with RaySession(opts):
        t_init = time.perf_counter() - t0
        with RayPool(opts, task, "train") as pool:
            list(pool.map_unordered([(_pid_unit, "none", {})] * 20))  # warm
            t1 = time.perf_counter()
            list(pool.map_unordered([(_pid_unit, "none", {})] * units))
            per = (time.perf_counter() - t1) / units * 1e3
    assert not ray.is_initialized()
    return t_init, per


PARTS = ("overhead", "generate", "evaluate", "table")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--task", default="push")
    ap.add_argument("--samples", type=int, default=200)
    ap.add_argument("--episodes", type=int, default=30)
    ap.add_argument("--units", type=int, default=500, help="empty units for the overhead figure")
    ap.add_argument("--parts", default=",".join(PARTS), help=f"comma list of {', '.join(PARTS)}")
    ap.add_argument("--generate-workers", default="1,2", help="worker counts of the generation runs")
    ap.add_argument("--repeats", type=int, default=1,
                    help="generation: local and Ray alternately this many times per worker count; "
                         "each pair's ratio and their median are printed (this machine is noisy)")
    args = ap.parse_args()
    parts = [x for x in args.parts.split(",") if x]
    bad = [x for x in parts if x not in PARTS]
    if bad or args.repeats < 1:
        ap.error(f"unknown part(s) {bad}; valid: {', '.join(PARTS)}" if bad else "--repeats must be >= 1")
    workers = [int(w) for w in args.generate_workers.split(",")]
    print(f"task {args.task}; generation {args.samples} samples; evaluation {args.episodes} episodes (heuristic); "
          f"table: random + heuristic cells of {args.episodes} episodes; parts {', '.join(parts)}", flush=True)
    per = None
    if "overhead" in parts:
        t_init, per = overhead_ms(args.task, args.units)
        print(f"ray.init (local instance): {t_init:.1f} s; scheduling overhead {per:.2f} ms per unit "
              f"({args.units} empty units, 2 actors)", flush=True)
    gen: dict = {}
    if "generate" in parts:
        for w in workers:
            for rep in range(args.repeats):
                for backend in ("local", "ray"):
                    with CpuMeter(period=2.0) as cpu:
                        dt, sha = generation(args.task, args.samples, w, backend)
                    gen.setdefault((backend, w), []).append(dt)
                    print(f"generate  {backend:5s} {w} worker(s), run {rep + 1}: {args.samples / dt * 3600:8.0f} "
                          f"samples/h ({dt:.1f} s; sha256 {sha[:12]}); {cpu.line()}", flush=True)
    ev = {}
    if "evaluate" in parts:
        ev[("local", 1)] = evaluation(args.task, args.episodes, 1, "local")
        print(f"evaluate  local 1 process  : {args.episodes / ev[('local', 1)] * 3600:8.0f} episodes/h "
              f"({ev[('local', 1)]:.1f} s)", flush=True)
        for w in (1, 2):
            ev[("ray", w)] = evaluation(args.task, args.episodes, w, "ray")
            print(f"evaluate  ray   {w} worker(s): {args.episodes / ev[('ray', w)] * 3600:8.0f} episodes/h "
                  f"({ev[('ray', w)]:.1f} s)", flush=True)
    tb = {}
    if "table" in parts:
        tb = {b: table(args.task, args.episodes, 2, b) for b in ("local", "ray")}
        for b, dt in tb.items():
            print(f"table     {b:5s} 2 workers  : {2 * args.episodes / dt * 3600:8.0f} episodes/h ({dt:.1f} s)",
                  flush=True)
    print("ratios (throughput ray / local, same worker count):")
    for w in workers if gen else ():
        pairs = [lo / ra for lo, ra in zip(gen[("local", w)], gen[("ray", w)])]
        print(f"  generate {w} worker(s): " + ", ".join(f"{r:.2f}" for r in pairs)
              + (f" (median {statistics.median(pairs):.2f})" if len(pairs) > 1 else ""))
    if ev:
        print(f"  evaluate 1 worker: {ev[('local', 1)] / ev[('ray', 1)]:.2f}; ray 2 workers vs local 1 process: "
              f"{ev[('local', 1)] / ev[('ray', 2)]:.2f}")
    if tb:
        print(f"  table 2 workers: {tb['local'] / tb['ray']:.2f}")
    if per is None or ("ray", 1) not in gen or not ev:
        return
    # projection: per-unit work measured on one actor (start-up included, so pessimistic for long
    # runs) + the driver's scheduling overhead per unit, which is the only serial part
    per_sample = statistics.median(gen[("ray", 1)]) / args.samples
    per_episode = ev[("ray", 1)] / args.episodes
    print("projection to N machines of 2 workers (units/h = 2N / per-unit time, capped by the driver at "
          f"3.6e6 / {per:.2f} ms = {3.6e6 / per:,.0f} units/h):")
    for n in (1, 4, 16, 64):
        print(f"  N={n:3d}: {min(2 * n / per_sample * 3600, 3.6e6 / per):12,.0f} samples/h, "
              f"{min(2 * n / per_episode * 3600, 3.6e6 / per):12,.0f} episodes/h")


if __name__ == "__main__":
    main()
