"""Shared fixtures: the `fbpack` command-line binary the package is checked against, the
repository's shipped dataset imported into a database, and small helpers."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]


def _target_dir() -> Path:
    if os.environ.get("CARGO_TARGET_DIR"):
        return Path(os.environ["CARGO_TARGET_DIR"])
    meta = subprocess.run(
        ["cargo", "metadata", "--format-version", "1", "--no-deps"],
        cwd=ROOT, check=True, capture_output=True, text=True,
    )
    return Path(json.loads(meta.stdout)["target_directory"])


@pytest.fixture(scope="session")
def cli() -> Path:
    """The `fbpack` binary: $FBPACK_BIN, or the workspace's release build (built here
    with cargo when missing; a test fails, not skips, where cargo cannot build it)."""
    given = os.environ.get("FBPACK_BIN")
    if given:
        path = Path(given)
        assert path.is_file(), f"FBPACK_BIN={given} is not a file"
        return path
    subprocess.run(
        ["cargo", "build", "--release", "-p", "fbpack-cli"], cwd=ROOT, check=True,
    )
    path = _target_dir() / "release" / "fbpack"
    assert path.is_file(), f"cargo built no {path}"
    return path


def run_cli(cli: Path, *args: str, ok: bool = True) -> subprocess.CompletedProcess:
    """Runs `fbpack ARGS` in the repository root; with `ok`, asserts that it succeeded."""
    r = subprocess.run([str(cli), *args], cwd=ROOT, capture_output=True, text=True)
    if ok:
        assert r.returncode == 0, f"fbpack {' '.join(args)}: {r.stderr}"
    return r


@pytest.fixture(scope="session")
def shipped_db(cli: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The shipped dataset (results/) imported into a fresh database by `fbpack import`."""
    db = tmp_path_factory.mktemp("shipped") / "reproduction.sqlite"
    run_cli(cli, "import", str(ROOT / "results"), "--db", str(db))
    return db


@pytest.fixture
def python() -> str:
    """This interpreter, for the tests that run a script in a subprocess."""
    return sys.executable
