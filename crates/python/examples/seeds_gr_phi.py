"""An fbpack session in Python: ten seeds of gamma = 0.4 rods, their g(r) with freud, and
a study's phi(gamma) from a results database into pandas, plotted with matplotlib.

    pip install ./crates/python freud-analysis pandas matplotlib
    fbpack import results/ --db reproduction.sqlite     # the shipped dataset
    python crates/python/examples/seeds_gr_phi.py --db reproduction.sqlite --out phi.png

Its numbers are checked by crates/python/tests/test_example.py.
"""

from __future__ import annotations

import argparse
from typing import List, Tuple

import numpy as np

import fbpack


def pack_seeds(n: int = 500, gamma: float = 0.4, n_tau: float = 1e4, seeds: int = 10) -> List[fbpack.Packing]:
    """One packing per seed 1..seeds (each the packing `fbpack pack --seed S` makes)."""
    return [fbpack.pack(n=n, gamma=gamma, n_tau=n_tau, seed=s, progress=False) for s in range(1, seeds + 1)]


def g_of_r(packings: List[fbpack.Packing], bins: int = 60, r_max: float = 3.0) -> Tuple[np.ndarray, np.ndarray]:
    """The centre-centre g(r) averaged over the packings, computed by freud."""
    import freud

    rdf = freud.density.RDF(bins=bins, r_max=r_max)
    for p in packings:
        rdf.compute(system=p.to_freud(), reset=False)
    return np.asarray(rdf.bin_centers), np.asarray(rdf.rdf)


def phi_of_gamma(db_path: str, study: str = "fig3"):
    """phi against gamma for one study: the pandas table of `fbpack query --study S --by
    gamma1` (mean, sem over seeds)."""
    df = fbpack.Database(db_path).query(study=study, by=["gamma1"])
    return df[["gamma1", "count", "phi_mean", "phi_sem", "s_mean"]]


def plot(table, out: str) -> None:
    """phi(gamma) with error bars, to a PNG (or any format matplotlib knows)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.errorbar(table["gamma1"], table["phi_mean"], yerr=table["phi_sem"], fmt="o-", ms=3)
    ax.set_xscale("symlog", linthresh=0.1)
    ax.set_xlabel("aspect ratio γ")
    ax.set_ylabel("packing fraction φ")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--db", default="reproduction.sqlite", help="results database (fbpack import results/ --db ...)")
    ap.add_argument("--study", default="fig3", help="the study whose phi(gamma) to plot")
    ap.add_argument("--out", default="phi_gamma.png", help="the figure file")
    ap.add_argument("--n", type=int, default=500, help="particles per packing")
    a = ap.parse_args()
    ps = pack_seeds(n=a.n)
    phis = np.array([p.phi for p in ps])
    print(f"10 seeds of gamma = 0.4, N = {a.n}: phi = {phis.mean():.4f} ± {phis.std(ddof=1) / np.sqrt(len(phis)):.4f}")
    r, g = g_of_r(ps)
    peak = r[np.argmax(g)]
    print(f"g(r): first peak at r = {peak:.3f} (g = {g.max():.2f}), g -> {g[-10:].mean():.3f} at r = {r[-1]:.2f}")
    table = phi_of_gamma(a.db, a.study)
    print(table.to_string(index=False))
    plot(table, a.out)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
