"""The GIL is released while packing: two Python threads pack at once."""

from __future__ import annotations

import subprocess
import sys
import threading
import time
import warnings

import fbpack

# about a second of CPU time each
KW = dict(n=2000, gamma=0.4, n_tau=1e4, seed=5)


def _timed(threads: int) -> float:
    """Seconds for `threads` Python threads packing KW at once."""
    out = []
    ts = [threading.Thread(target=lambda: out.append(fbpack.pack(**KW))) for _ in range(threads)]
    t = time.perf_counter()
    for th in ts:
        th.start()
    for th in ts:
        th.join()
    dt = time.perf_counter() - t
    assert len(out) == threads and len({p.to_json() for p in out}) == 1
    return dt


def _processes(k: int) -> float:
    """Seconds for `k` processes packing KW at once (no GIL between them)."""
    code = f"import fbpack; fbpack.pack(**{KW!r}, progress=False)"
    t = time.perf_counter()
    ps = [subprocess.Popen([sys.executable, "-c", code]) for _ in range(k)]
    assert all(p.wait() == 0 for p in ps)
    return time.perf_counter() - t


def test_two_threads_pack_in_parallel():
    # Two threads must pack in under 1.6 times one's time. On a machine shared with other
    # work the second core may not be free: then two processes (which share no GIL) do
    # no better, and the threads are held to what the processes reached (within 15 %),
    # with a warning that says so; the GIL itself is checked independently of the load
    # by test_python_runs_while_a_packing_runs.
    tries = []
    for _ in range(4):
        one = _timed(1)
        two = _timed(2)
        one = min(one, _timed(1))
        if two / one < 1.6:
            return
        procs = _processes(2) / _processes(1)
        tries.append((round(two / one, 3), round(procs, 3)))
        if procs >= 1.6 and two / one <= 1.15 * procs:
            warnings.warn(
                f"two threads took {two / one:.2f} times one's time, two processes "
                f"{procs:.2f} times: this machine had no second core free",
                stacklevel=1,
            )
            return
    raise AssertionError(
        f"(two threads / one, two processes / one) per try: {tries}: the threads do not "
        "run in parallel (GIL held?)"
    )


def test_python_runs_while_a_packing_runs():
    # independent of the machine's load: the calling thread keeps running Python code
    done = threading.Event()
    th = threading.Thread(target=lambda: (fbpack.pack(**KW), done.set()))
    spins = 0
    th.start()
    time.sleep(0.05)
    t = time.perf_counter()
    while not done.is_set():
        spins += 1
    dt = time.perf_counter() - t
    th.join()
    # a GIL held by the packer would leave this loop a few switches in ~0.1 s chunks
    assert dt > 0.2 and spins / dt > 1e5, (spins, dt)
