"""The GIL is released while packing: two Python threads pack at once."""

from __future__ import annotations

import hashlib
import threading
import time

import fbpack

# about a second of CPU time each
KW = dict(n=2000, gamma=0.4, n_tau=1e4, seed=5)


def _timed(threads: int) -> float:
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


def test_two_threads_pack_in_parallel():
    # the machine may be shared: take the best of three tries of (one, two, one)
    ratios = []
    for _ in range(3):
        one = _timed(1)
        two = _timed(2)
        one = min(one, _timed(1))
        ratios.append(two / one)
        if ratios[-1] < 1.6:
            break
    assert min(ratios) < 1.6, (
        f"two threads took {ratios} times one's time (GIL held?); for comparison, two "
        f"threads of sha256, which releases the GIL, took {_reference():.2f} times one's "
        "(near 2 there: the machine had no second core free)"
    )


def _reference() -> float:
    data = b"x" * 100_000_000

    def timed(k: int) -> float:
        ts = [threading.Thread(target=lambda: hashlib.sha256(data).digest()) for _ in range(k)]
        t = time.perf_counter()
        for th in ts:
            th.start()
        for th in ts:
            th.join()
        return time.perf_counter() - t

    return timed(2) / timed(1)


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
