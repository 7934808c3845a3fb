"""The per-call overhead of fbpack.pack against `fbpack pack`, less process start.

    python crates/python/bench/overhead.py --fbpack target/release/fbpack --pairs 10

Runs the same packing in turns, A B A B ...: A is `fbpack.pack(...)` in this process,
timed around the whole call (parameters, validation, the run, the Packing with its
arrays); B is `fbpack pack` with the same flags, timed by the command itself
(`wall_seconds`: the run loop, without process start, flag parsing or output). The
ratio A/B is taken pair by pair and its median printed (docs/PYTHON.md), for wall time
and for CPU time (this process's `time.process_time()` against `cpu_seconds`), which a
busy machine disturbs less.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import time

import fbpack


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fbpack", required=True, help="the fbpack binary")
    ap.add_argument("--pairs", type=int, default=10, help="pairs of runs (after one warm-up pair)")
    ap.add_argument("--n", type=int, default=2000)
    ap.add_argument("--gamma", type=float, default=0.4)
    ap.add_argument("--n-tau", type=float, default=1e4)
    a = ap.parse_args()
    kw = dict(n=a.n, gamma=a.gamma, n_tau=a.n_tau, seed=1, progress=False)
    flags = ["pack", "--n", str(a.n), "--gamma", str(a.gamma), "--n-tau", str(a.n_tau), "--seed", "1"]
    rows = {"wall": ([], [], []), "cpu": ([], [], [])}
    for i in range(a.pairs + 1):
        t, c = time.perf_counter(), time.process_time()
        fbpack.pack(**kw)
        py = {"wall": time.perf_counter() - t, "cpu": time.process_time() - c}
        out = subprocess.run([a.fbpack, *flags], check=True, capture_output=True, text=True).stdout
        said = dict(line.split()[:2] for line in out.splitlines() if line.strip())
        cli = {"wall": float(said["wall_seconds"]), "cpu": float(said["cpu_seconds"])}
        if i == 0:
            continue  # warm-up
        for k, (p, q, r) in rows.items():
            p.append(py[k])
            q.append(cli[k])
            r.append(py[k] / cli[k])
    med = statistics.median
    print(f"N {a.n}, gamma {a.gamma}, n_tau {a.n_tau:g}, {a.pairs} pairs")
    for k, (p, q, r) in rows.items():
        print(f"{k}: fbpack.pack (whole call) median {med(p):.4f} s  [{min(p):.4f}, {max(p):.4f}]")
        print(f"{k}: fbpack pack ({k}_seconds) median {med(q):.4f} s  [{min(q):.4f}, {max(q):.4f}]")
        print(f"{k}: ratio Python/CLI pair by pair: median {med(r):.4f}  [{min(r):.4f}, {max(r):.4f}]")


if __name__ == "__main__":
    main()
