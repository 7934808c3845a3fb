"""fbpack.analyze against `fbpack analyze --format json`."""

from __future__ import annotations

import json

import pytest

import fbpack
from conftest import ROOT, run_cli


@pytest.mark.parametrize(
    "kwargs,flags",
    [
        (dict(), []),
        (dict(gap=1e-2), ["--gap", "0.01"]),
        (dict(gap=[1e-3, 0.03], bins=50, r_max=3.0), ["--gap", "1e-3", "--gap", "0.03", "--bins", "50", "--r-max", "3"]),
    ],
)
def test_analyze_is_the_commands(cli, tmp_path, kwargs, flags):
    path = tmp_path / "p.json"
    fbpack.pack(n=500, gamma=0.4, n_tau=1e4, seed=2).save(path)
    r = run_cli(cli, "analyze", str(path), *flags, "--format", "json")
    assert fbpack.analyze(fbpack.load(path), **kwargs) == json.loads(r.stdout)


def test_a_shipped_gzipped_packing_analyses_as_the_command(cli):
    path = sorted((ROOT / "results" / "packings").glob("spheres-*.json.gz"))[0]
    r = run_cli(cli, "analyze", str(path), "--gap", "0.01", "--format", "json")
    assert fbpack.analyze(fbpack.load(path), gap=0.01) == json.loads(r.stdout)


def test_bad_options_are_named():
    p = fbpack.pack(n=300, n_tau=1000)
    for kwargs, word in [(dict(gap=2.0), "gap"), (dict(gap=-1.0), "gap"), (dict(bins=0), "bins"), (dict(r_max=-1.0), "r_max")]:
        with pytest.raises(ValueError) as e:
            fbpack.analyze(p, **kwargs)
        assert word in str(e.value)
