"""Results databases from Python: :class:`Database` (pandas tables of ``fbpack query``
and ``fbpack export``, stored packings) and :func:`run` (a study, as ``fbpack run``)."""

from __future__ import annotations

import json
import os
from typing import Any, Dict, List, Optional, Sequence, Union

from . import _fbpack
from ._packing import Packing, PathLike
from ._progress import Progress, run_hook

Names = Union[None, str, Sequence[str]]

# the statistics objects of a query row ({"mean", "std", "sem", "count"} or null)
_STATS = ("phi", "s")
_STAT_FIELDS = ("mean", "std", "sem", "count")


def _names(v: Names, what: str) -> Optional[List[str]]:
    if v is None:
        return None
    if isinstance(v, str):
        return [p.strip() for p in v.split(",") if p.strip()]
    out = list(v)
    if not all(isinstance(x, str) for x in out):
        raise TypeError(f"{what} must be a string or a list of strings, not {v!r}")
    return out


def _pandas() -> Any:
    try:
        import pandas  # noqa: PLC0415
    except ImportError as e:
        raise ImportError("fbpack.Database tables need pandas: pip install pandas") from e
    return pandas


def query_frame(rows: List[Dict[str, Any]]) -> Any:
    """The DataFrame of ``fbpack query --format json`` rows: one column per key of the
    JSON objects, except that the statistics ``phi`` and ``s`` ({"mean", "std", "sem",
    "count"}, or null for spheres' S) become ``phi_mean``, ``phi_std``, ``phi_sem``,
    ``phi_count`` and ``s_mean`` ... (NaN where null); ``contacts`` stays one column of
    objects (None where no analysis is stored). The grouping parameters come first, in
    the table's order, then ``count``, the statistics and ``contacts``."""
    pd = _pandas()
    names = [row["name"] for row in _fbpack.param_table()]
    first = ["count", "phi", "s", "iterations_mean", "cpu_seconds_mean", "contacts"]
    flat = []
    for r in rows:
        o: Dict[str, Any] = {}
        keys = [k for k in names if k in r] + [k for k in first if k in r]
        for k in keys + [k for k in r if k not in keys]:
            v = r[k]
            if k in _STATS:
                for f in _STAT_FIELDS:
                    o[f"{k}_{f}"] = None if v is None else v[f]
            else:
                o[k] = v
        flat.append(o)
    return pd.DataFrame(flat)


def jobs_frame(rows: List[Dict[str, Any]]) -> Any:
    """The DataFrame of ``fbpack export --format json`` rows: ``job``, then one column
    per settable parameter in the table's order (the ``params`` object spread, as
    ``fbpack export --format csv`` has them; None where a job has none, as gamma2 for one
    species), then the results; ``analysis`` stays one column of objects."""
    pd = _pandas()
    order = [row["name"] for row in _fbpack.param_table()]
    flat = []
    for r in rows:
        o: Dict[str, Any] = {"job": r["job"]}
        params = r["params"]
        o.update({k: params.get(k) for k in order})
        o.update({k: v for k, v in params.items() if k not in o})
        o.update({k: v for k, v in r.items() if k not in ("job", "params")})
        flat.append(o)
    return pd.DataFrame(flat)


class Database:
    """A results database (the SQLite file of ``fbpack run`` or ``fbpack import``).

    Args:
        path: the database file; it must exist (``fbpack.DatabaseError`` otherwise).

    Every request opens the file anew, so a Database may be read while ``fbpack run``
    (or :func:`fbpack.run`) writes it.
    """

    def __init__(self, path: PathLike = "fbpack.sqlite") -> None:
        self._db = _fbpack.Database(os.fspath(path))

    @property
    def path(self) -> str:
        """The database file."""
        return os.fspath(self._db.path)

    def __repr__(self) -> str:
        return f"fbpack.Database({self.path!r})"

    def studies(self) -> List[str]:
        """The studies' names, as ``fbpack status`` lists them."""
        return list(self._db.studies())

    def status(self) -> Any:
        """``fbpack status``'s table as a DataFrame: per study its jobs by state
        (``total``, ``pending``, ``running``, ``done``, ``failed``) and
        ``cpu_seconds_done``."""
        return _pandas().DataFrame(json.loads(self._db.status_json()))

    def query_records(
        self, study: Optional[str] = None, by: Names = None, where: Names = None
    ) -> List[Dict[str, Any]]:
        """The rows of ``fbpack query --format json`` as dicts (see :meth:`query`)."""
        return json.loads(self.query_json(study, by, where))

    def query_json(self, study: Optional[str] = None, by: Names = None, where: Names = None) -> str:
        """The text ``fbpack query --format json`` prints, byte for byte (see :meth:`query`)."""
        return self._db.query_json(study, _names(by, "by"), _names(where, "where") or [])

    def query(self, study: Optional[str] = None, by: Names = None, where: Names = None) -> Any:
        """Per grid point (seeds folded): the mean, std, sem and count of phi and S,
        the mean iterations and CPU seconds, and the stored contacts, as a DataFrame:
        the rows of ``fbpack query --format json`` (``phi`` and ``s`` spread into
        ``phi_mean``, ``phi_std``, ``phi_sem``, ``phi_count``, ``s_mean`` ...).

        Args:
            study: only the jobs of this study (``--study``; None: every finished job).
            by: the parameters to group by, a list or a comma-separated string
                (``--by``, e.g. ``["gamma1"]`` or ``"gamma1,eps_r"``; None: the study's
                grid parameters, or every parameter but the seed).
            where: conditions on parameters, a string or a list (``--where``, e.g.
                ``"eps_r=0.02"`` or ``["gamma1>=1", "n=2000"]``; operators
                = != < <= > >=; ``gamma2=null`` for one species).
        """
        return query_frame(self.query_records(study, by, where))

    def jobs_records(self, study: Optional[str] = None, where: Names = None) -> List[Dict[str, Any]]:
        """The rows of ``fbpack export --format json`` as dicts (see :meth:`jobs`)."""
        return json.loads(self._db.jobs_json(study, _names(where, "where") or []))

    def jobs(self, study: Optional[str] = None, where: Names = None) -> Any:
        """The finished jobs, one row each, as a DataFrame: the rows of ``fbpack export
        --format json`` with their ``params`` spread into one column per parameter
        (``job``, ``n``, ``gamma1``, ..., ``seed``, ``phi``, ``nematic_s``,
        ``iterations``, ``cpu_seconds``, ..., ``analysis``).

        Args:
            study: only the jobs of this study (None: every finished job).
            where: conditions on parameters, as for :meth:`query`.
        """
        return jobs_frame(self.jobs_records(study, where))

    def packing(self, job: str) -> Packing:
        """The final packing of a finished job, by its id or a unique prefix of it (as
        ``fbpack export --job``)."""
        return Packing(self._db.packing(job))


def run(
    sweep: PathLike,
    db: PathLike = "fbpack.sqlite",
    jobs: Optional[int] = None,
    checkpoint_every: float = 30.0,
    threads_per_job: int = 1,
    tail_threads: bool = False,
    check_all_pairs: bool = False,
    progress: Progress = None,
) -> Dict[str, Any]:
    """Run a study as ``fbpack run SWEEP --db DB`` does: expand the sweep file into jobs,
    store them, run those not done yet (running it again resumes).

    The GIL is released while the jobs run. Ctrl-C (KeyboardInterrupt) stops the run
    within about a second: every running job is checkpointed and given back, and running
    the same call again resumes from the checkpoints.

    Args:
        sweep: the study's sweep file (TOML; see sweeps/quick.toml).
        db: the database file (``--db``); created if missing.
        jobs: worker threads (``--jobs``; None: the available cores).
        checkpoint_every: seconds between checkpoints of each running job
            (``--checkpoint-every``).
        threads_per_job: threads inside each job (``--threads-per-job``); results are
            bit-identical for any number.
        tail_threads: on the study's tail, let a job use the idle workers' threads
            (``--tail-threads``).
        check_all_pairs: also check every packing over all N(N-1)/2 pairs
            (``--check-all-pairs``).
        progress: None: a tqdm bar of the jobs where tqdm is installed and standard
            error is a terminal; True: a tqdm bar; False: nothing; a callable: called
            with a dict per event (``{"event": "begin", "study", "total", "done",
            "todo"}``, then ``"started"``, ``"finished"`` (with ``phi``,
            ``nematic_s``, ``cpu_seconds``), ``"failed"`` (with ``error``),
            ``"released"``, ``"lost"``, each with ``job`` and ``describe``); an
            exception it raises stops the run as Ctrl-C does and propagates.

    Returns:
        A dict: ``study``; this run's ``finished``, ``failed``, ``released`` and
        ``stopped``; the study's ``total``, ``done``, ``pending`` and ``failed_total``.
    """
    hook, close = run_hook(progress)
    try:
        out = _fbpack.run(
            os.fspath(sweep),
            os.fspath(db),
            jobs,
            float(checkpoint_every),
            threads_per_job,
            tail_threads,
            check_all_pairs,
            hook,
        )
    finally:
        close()
    return json.loads(out)
