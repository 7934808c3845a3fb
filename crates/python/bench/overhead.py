"""The per-call overhead of fbpack.pack against `fbpack pack`, less process start.

    python crates/python/bench/overhead.py --fbpack target/release/fbpack --pairs 10

Runs the same packing in turns, A B A B ...: A is `fbpack.pack(...)` in this process,
timed around the whole call (parameters, validation, the run, the Packing with its
arrays); B is `fbpack pack` with the same flags, timed by the command itself
(`wall_seconds`: the run loop, without process start, flag parsing or output). The
ratio A/B is taken pair by pair and its median printed (docs/PYTHON.md).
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
    ratios, py, cli = [], [], []
    for i in range(a.pairs + 1):
        t = time.perf_counter()
        fbpack.pack(**kw)
        dt_py = time.perf_counter() - t
        out = subprocess.run([a.fbpack, *flags], check=True, capture_output=True, text=True).stdout
        dt_cli = float(next(line.split()[1] for line in out.splitlines() if line.startswith("wall_seconds")))
        if i == 0:
            continue  # warm-up
        py.append(dt_py)
        cli.append(dt_cli)
        ratios.append(dt_py / dt_cli)
    med = statistics.median
    print(f"N {a.n}, gamma {a.gamma}, n_tau {a.n_tau:g}, {a.pairs} pairs")
    print(f"fbpack.pack (whole call)   median {med(py):.4f} s  min {min(py):.4f}  max {max(py):.4f}")
    print(f"fbpack pack (wall_seconds) median {med(cli):.4f} s  min {min(cli):.4f}  max {max(cli):.4f}")
    print(f"ratio Python/CLI, pair by pair: median {med(ratios):.4f}  min {min(ratios):.4f}  max {max(ratios):.4f}")


if __name__ == "__main__":
    main()
