"""The example script's numbers: its packings are `fbpack pack`'s, its g(r) has the first
peak of a dense packing at contact, its phi(gamma) table is `fbpack query`'s."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

import fbpack
from conftest import ROOT, run_cli

freud = pytest.importorskip("freud")
pytest.importorskip("matplotlib")
pytest.importorskip("pandas")

sys.path.insert(0, str(ROOT / "crates" / "python" / "examples"))
import seeds_gr_phi as ex  # noqa: E402


def test_the_seeds_are_the_commands_packings(cli, tmp_path):
    ps = ex.pack_seeds(n=300, seeds=10)
    assert len(ps) == 10 and len({p.phi for p in ps}) == 10
    for seed in (1, 10):
        out = tmp_path / f"s{seed}.json"
        run_cli(cli, "pack", "--n", "300", "--gamma", "0.4", "--n-tau", "10000", "--seed", str(seed), "--out", str(out))
        assert ps[seed - 1].to_json() == out.read_bytes()
    r, g = ex.g_of_r(ps, bins=60, r_max=3.0)
    d = float(np.mean(ps[0].diameters))
    length = float(np.mean(ps[0].lengths))
    peak = r[np.argmax(g)]
    # a dense packing's first neighbours touch: the peak lies between d and d + l
    assert d * 0.95 <= peak <= d + length + 0.1, (peak, d, length)
    assert g.max() > 2.0
    assert g[r < 0.5 * d].max() == 0.0, "no centres closer than half a diameter"
    assert abs(g[-10:].mean() - 1.0) < 0.1, "g(r) -> 1 far away"


def test_phi_of_gamma_is_the_query_and_the_script_runs(cli, shipped_db, tmp_path):
    table = ex.phi_of_gamma(str(shipped_db), "fig3")
    rows = json.loads(run_cli(cli, "query", "--db", str(shipped_db), "--study", "fig3", "--by", "gamma1", "--format", "json").stdout)
    assert table["gamma1"].tolist() == [r["gamma1"] for r in rows]
    assert table["phi_mean"].tolist() == [r["phi"]["mean"] for r in rows]
    # the paper's peak: phi is highest near gamma = 0.4-0.6, and falls for long rods
    best = table.loc[table["phi_mean"].idxmax(), "gamma1"]
    assert 0.2 <= best <= 1.0 and table["phi_mean"].iloc[-1] < 0.4
    out = tmp_path / "phi.png"
    r = subprocess.run(
        [sys.executable, str(ROOT / "crates/python/examples/seeds_gr_phi.py"), "--db", str(shipped_db), "--out", str(out), "--n", "300"],
        capture_output=True, text=True, timeout=300,
    )
    assert r.returncode == 0, r.stderr
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "10 seeds of gamma = 0.4" in r.stdout and "first peak" in r.stdout


def test_to_freud_is_the_box_and_the_centres(tmp_path):
    p = fbpack.pack(n=300, n_tau=1000)
    box, points = p.to_freud()
    assert isinstance(box, freud.box.Box) and box.L.tolist() == pytest.approx([p.box] * 3)
    assert points.shape == (300, 3) and (np.abs(points) <= p.box / 2 + 1e-9).all()
    # the same positions, shifted by half the box (modulo the box)
    diff = points + p.box / 2 - p.centers
    diff -= p.box * np.round(diff / p.box)
    assert np.abs(diff).max() < 1e-9 * p.box
