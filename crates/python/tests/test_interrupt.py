"""Ctrl-C: SIGINT stops `pack` and `run` within a second with KeyboardInterrupt, and a
study keeps its checkpoints (running it again resumes from them)."""

from __future__ import annotations

import json
import signal
import sqlite3
import subprocess
import textwrap
import time
from pathlib import Path

import fbpack

PACK = textwrap.dedent(
    """
    import sys, fbpack
    def progress(i, nom, act):
        print("running", i, flush=True)
    try:
        fbpack.pack(n=20000, gamma=0.4, n_tau=1e6, progress=progress)
    except KeyboardInterrupt:
        print("KeyboardInterrupt", flush=True)
        sys.exit(3)
    print("finished", flush=True)
    """
)

RUN = textwrap.dedent(
    """
    import sys, fbpack
    def progress(ev):
        print(ev["event"], flush=True)
    try:
        fbpack.run(sys.argv[1], db=sys.argv[2], jobs=2, checkpoint_every=0.2, progress=progress)
    except KeyboardInterrupt:
        print("KeyboardInterrupt", flush=True)
        sys.exit(3)
    print("finished", flush=True)
    """
)

SWEEP = """
name = "interrupt"
description = "long jobs to interrupt"
replicas = 2
n = 4000
n_tau = 1000000
[grid]
gamma1 = [0.4]
"""


def _interrupt(cmd: list[str], ready: str, after: float) -> "tuple[float, str]":
    """Starts `cmd`, waits for a line `ready` and `after` seconds more, sends SIGINT;
    returns the seconds from the signal to the exit and the output."""
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    lines = []
    assert p.stdout is not None
    for line in p.stdout:
        lines.append(line)
        if line.startswith(ready):
            break
    else:
        raise AssertionError(f"{cmd} ended before `{ready}`: {p.stderr.read() if p.stderr else ''}")
    time.sleep(after)
    t = time.perf_counter()
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=30)
    dt = time.perf_counter() - t
    assert p.returncode == 3, (p.returncode, out, err)
    return dt, "".join(lines) + out


def test_ctrl_c_stops_a_packing_within_a_second(python):
    dt, out = _interrupt([python, "-c", PACK], "running", 0.5)
    assert out.strip().endswith("KeyboardInterrupt") and "finished" not in out
    assert dt < 1.0, f"{dt:.2f} s from SIGINT to the exit"


def test_ctrl_c_stops_a_study_which_keeps_its_checkpoints(python, tmp_path: Path):
    sweep = tmp_path / "interrupt.toml"
    sweep.write_text(SWEEP)
    db = tmp_path / "i.sqlite"
    # past the first checkpoint (0.2 s) of both jobs
    dt, out = _interrupt([python, "-c", RUN, str(sweep), str(db)], "started", 1.5)
    assert out.strip().endswith("KeyboardInterrupt"), out
    assert "released" in out, out
    assert dt < 1.0, f"{dt:.2f} s from SIGINT to the exit"
    with sqlite3.connect(db) as c:
        (cps,) = c.execute("SELECT count(*) FROM checkpoints WHERE iteration > 0").fetchone()
        (pending,) = c.execute("SELECT count(*) FROM jobs WHERE status = 'pending'").fetchone()
    assert cps == 2 and pending == 2, (cps, pending)
    status = fbpack.Database(db).status()
    assert status["pending"].tolist() == [2] and status["done"].tolist() == [0]
    # running again resumes both from their checkpoints (stopped again at once)
    resumed = []

    def progress(ev):
        if ev["event"] == "started":
            resumed.append(ev["resumed_from"])
            raise KeyboardInterrupt

    try:
        fbpack.run(sweep, db=db, jobs=2, progress=progress)
    except KeyboardInterrupt:
        pass
    assert resumed and all(r is not None and r > 0 for r in resumed), resumed
    print(json.dumps(resumed))
