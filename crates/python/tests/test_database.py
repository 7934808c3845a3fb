"""fbpack.Database against the command line on the shipped dataset (results/, imported by
`fbpack import`): query, export, status, stored packings."""

from __future__ import annotations

import json
import math

import pytest

import fbpack
from conftest import ROOT, run_cli

import pandas as pd  # noqa: E402  (core: Database returns DataFrames)

# (study, by, where) and the same as flags
QUERIES = [
    (None, None, None, []),
    ("fig3", None, None, ["--study", "fig3"]),
    ("fig2", ["gamma1"], "eps_r=0.02", ["--study", "fig2", "--by", "gamma1", "--where", "eps_r=0.02"]),
    ("fig2", "eps,eps_r,gamma1", ["gamma1>=1", "eps=0.1"],
     ["--study", "fig2", "--by", "eps,eps_r,gamma1", "--where", "gamma1>=1", "--where", "eps=0.1"]),
    ("fig3", None, "gamma2=null", ["--study", "fig3", "--where", "gamma2=null"]),
    ("fig5", ["gamma1", "gamma2", "x1"], "x1>0.4", ["--study", "fig5", "--by", "gamma1,gamma2,x1", "--where", "x1>0.4"]),
]


def same(a, b) -> bool:
    """Equal values, NaN and None both standing for JSON's null."""
    missing = lambda v: v is None or (isinstance(v, float) and math.isnan(v))  # noqa: E731
    if missing(a) or missing(b):
        return missing(a) and missing(b)
    return a == b


@pytest.mark.parametrize("study,by,where,flags", QUERIES)
def test_query_is_the_commands(cli, shipped_db, study, by, where, flags):
    r = run_cli(cli, "query", "--db", str(shipped_db), *flags, "--format", "json")
    db = fbpack.Database(shipped_db)
    assert db.query_json(study, by, where) == r.stdout
    rows = json.loads(r.stdout)
    assert rows, "the dataset has rows for this query"
    df = db.query(study=study, by=by, where=where)
    assert isinstance(df, pd.DataFrame) and len(df) == len(rows)
    for i, row in enumerate(rows):
        for k, v in row.items():
            if k in ("phi", "s"):
                for f in ("mean", "std", "sem", "count"):
                    assert same(df[f"{k}_{f}"].iloc[i], None if v is None else v[f]), (i, k, f)
            else:
                assert k in df.columns
                got = df[k].iloc[i]
                assert got == v if isinstance(v, dict) else same(got, v), (i, k, got, v)


def test_the_issues_example_query(shipped_db):
    df = fbpack.Database(shipped_db).query(by=["gamma1"], where="eps_r=0.02")
    assert list(df.columns[:2]) == ["gamma1", "count"] and len(df) > 5
    assert df["gamma1"].is_monotonic_increasing and df["phi_mean"].between(0.0, 0.75).all()


def test_jobs_are_the_export(cli, shipped_db):
    r = run_cli(cli, "export", "--db", str(shipped_db), "--study", "fig3-start", "--format", "json")
    db = fbpack.Database(shipped_db)
    assert db._db.jobs_json("fig3-start", []) == r.stdout
    rows = json.loads(r.stdout)
    df = db.jobs("fig3-start")
    assert len(df) == len(rows) == 10
    # the columns of `fbpack export --format csv`: the job, the parameters in the table's order
    names = [row["name"] for row in fbpack.params()]
    assert list(df.columns[: 1 + len(names)]) == ["job", *names]
    for i, row in enumerate(rows):
        assert df["job"].iloc[i] == row["job"]
        for k, v in row["params"].items():
            assert same(df[k].iloc[i], v), (k, v)
        for k in ("phi", "nematic_s", "iterations", "cpu_seconds", "converged"):
            assert same(df[k].iloc[i], row[k]), k


def test_studies_and_status_are_the_commands(cli, shipped_db):
    r = run_cli(cli, "status", "--db", str(shipped_db))
    names = [line.split()[0] for line in r.stdout.splitlines()[1:] if line.strip()]
    db = fbpack.Database(shipped_db)
    assert db.studies()[: len(names)] == names[: len(db.studies())]
    st = db.status()
    assert set(st["study"]) == set(db.studies())
    fig3 = st[st["study"] == "fig3"].iloc[0]
    assert (fig3["total"], fig3["done"], fig3["pending"]) == (190, 190, 0)


def test_a_stored_packing_is_the_export_and_analyses_as_the_command(cli, shipped_db, tmp_path):
    name = sorted((ROOT / "results" / "packings").glob("*.json.gz"))[0].name
    prefix = name.rsplit("-", 1)[1].split(".")[0]
    db = fbpack.Database(shipped_db)
    p = db.packing(prefix)
    out = tmp_path / "job.json"
    run_cli(cli, "export", "--db", str(shipped_db), "--job", prefix, "--out", str(out))
    assert p.to_json() == out.read_bytes()
    r = run_cli(cli, "analyze", prefix, "--db", str(shipped_db), "--format", "json")
    assert fbpack.analyze(p) == json.loads(r.stdout)


def test_database_errors_are_named(shipped_db, tmp_path):
    with pytest.raises(fbpack.DatabaseError):
        fbpack.Database(tmp_path / "missing.sqlite")
    db = fbpack.Database(shipped_db)
    with pytest.raises(fbpack.DatabaseError) as e:
        db.packing("ffffffffffff")
    assert "ffffffffffff" in str(e.value)
    with pytest.raises(ValueError) as e:
        db.query(by=["gama1"])
    assert "gama1" in str(e.value)
    with pytest.raises(ValueError) as e:
        db.query(where="gamma1~1")
    assert "where" in str(e.value)


def test_run_is_the_commands(cli, tmp_path):
    sweep = tmp_path / "tiny.toml"
    sweep.write_text(
        'name = "tiny"\ndescription = "two seeds"\nreplicas = 2\nn = 300\nn_tau = 1000\n'
        "[grid]\ngamma1 = [0.0, 0.4]\n"
    )
    events = []
    out = fbpack.run(sweep, db=tmp_path / "py.sqlite", jobs=2, progress=events.append)
    assert (out["finished"], out["done"], out["stopped"]) == (4, 4, False)
    kinds = [e["event"] for e in events]
    assert kinds[0] == "begin" and kinds.count("finished") == 4 and kinds.count("started") == 4
    run_cli(cli, "run", str(sweep), "--db", str(tmp_path / "cli.sqlite"), "--jobs", "2", "-q")
    a = fbpack.Database(tmp_path / "py.sqlite").jobs("tiny")
    b = fbpack.Database(tmp_path / "cli.sqlite").jobs("tiny")
    keys = ["job", "phi", "nematic_s", "iterations"]
    assert a.sort_values("job")[keys].equals(b.sort_values("job")[keys])
    again = fbpack.run(sweep, db=tmp_path / "py.sqlite", progress=False)
    assert again["finished"] == 0 and again["done"] == 4


def test_run_refuses_bad_arguments(tmp_path):
    with pytest.raises(ValueError, match="jobs must be at least 1"):
        fbpack.run(ROOT / "sweeps" / "quick.toml", db=tmp_path / "x.sqlite", jobs=0)
    with pytest.raises(ValueError, match="checkpoint_every"):
        fbpack.run(ROOT / "sweeps" / "quick.toml", db=tmp_path / "x.sqlite", checkpoint_every=0)
    with pytest.raises(ValueError, match="missing.toml"):
        fbpack.run(tmp_path / "missing.toml", db=tmp_path / "x.sqlite")
