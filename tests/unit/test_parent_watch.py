"""A worker spawned by a driver that is then killed (SIGKILL: no `finally` runs) ends by itself when
it called die_with_parent(), and runs on as an orphan when it did not (the control)."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time

from helpers import alive

DRIVER = textwrap.dedent("""
    import multiprocessing as mp, sys, time
    from a3d_bench.scale.parent_watch import die_with_parent

    def work(watch):
        if watch:
            die_with_parent(poll_s=0.1)
        time.sleep(120)

    if __name__ == "__main__":
        ctx = mp.get_context("spawn")
        procs = [ctx.Process(target=work, args=(w,)) for w in (True, False)]
        for p in procs:
            p.start()
        print(procs[0].pid, procs[1].pid, flush=True)
        time.sleep(120)
""")


def test_a_worker_ends_with_its_killed_driver(tmp_path):
    script = tmp_path / "driver.py"
    script.write_text(DRIVER)
    driver = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, text=True)
    watched, unwatched = (int(x) for x in driver.stdout.readline().split())
    try:
        time.sleep(1.0)  # both workers are up and sleeping
        assert alive(watched) and alive(unwatched)
        driver.send_signal(signal.SIGKILL)
        driver.wait(timeout=10)
        deadline = time.time() + 10
        while alive(watched) and time.time() < deadline:
            time.sleep(0.1)
        assert not alive(watched), "the watched worker outlived its driver by 10 s"
        assert alive(unwatched), "the control worker should run on as an orphan"
    finally:
        for pid in (watched, unwatched):
            if alive(pid):
                os.kill(pid, signal.SIGKILL)
