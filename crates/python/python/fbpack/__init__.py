"""fbpack from Python: dense random packings of spheres and spherocylinders with the
force-biased algorithm, and whole parameter studies of them.

    >>> import fbpack
    >>> p = fbpack.pack(n=500, gamma=0.4, n_tau=1e4, seed=1)
    >>> p.phi, p.centers.shape

- :func:`pack` makes one packing, exactly as ``fbpack pack`` does (bit for bit);
- :class:`Packing` holds it as numpy arrays; :func:`load` reads a packing file;
- :func:`analyze` is ``fbpack analyze --format json``;
- :class:`Database` reads a results database into pandas; :func:`run` runs a study.

Parameters, their defaults and domains come from the one parameter table of the kernel
(:func:`params` lists them; ``fbpack params`` prints the same table).
"""

from __future__ import annotations

import inspect
from typing import Any, Dict, List

from . import _fbpack
from ._database import Database, run
from ._packing import Packing, analyze, load
from ._progress import Progress, pack_hook

__version__: str = _fbpack.__version__
NoPacking = _fbpack.NoPacking
DatabaseError = _fbpack.DatabaseError

__all__ = [
    "pack",
    "params",
    "resolve",
    "Packing",
    "load",
    "analyze",
    "Database",
    "run",
    "NoPacking",
    "DatabaseError",
    "__version__",
]

_TABLE: List[Dict[str, Any]] = _fbpack.param_table()


def params() -> List[Dict[str, Any]]:
    """Every parameter of :func:`pack`, one dict each in the table's order: ``keyword``
    (the argument), ``name`` (the sweep key and database column), ``integer``, ``auto``
    (whether "auto" is allowed), ``default``, ``default_text``, ``domain`` and ``help``."""
    return [dict(row) for row in _TABLE]


def resolve(**parameters: Any) -> Dict[str, Any]:
    """The numbers the parameters of :func:`pack` resolve to (defaults, "auto", eq. 17),
    validated as ``fbpack pack`` validates them; a refused value raises ValueError naming
    the parameter."""
    import json  # noqa: PLC0415

    return json.loads(_fbpack.resolve(**parameters))


def pack(
    *,
    threads: int = 1,
    sort_period: int = _fbpack.DEFAULT_SORT_PERIOD,
    check: bool = False,
    progress: Progress = None,
    **parameters: Any,
) -> Packing:
    # the docstring and the signature are made from the parameter table below
    for name, v in (("threads", threads), ("sort_period", sort_period)):
        if isinstance(v, bool) or not isinstance(v, int) or v < (1 if name == "threads" else 0):
            least = 1 if name == "threads" else 0
            raise ValueError(f"{name} must be an integer >= {least}, not {v!r}")
    hook, close = pack_hook(progress)
    try:
        doc = _fbpack.pack(parameters, threads, sort_period, bool(check), hook)
    finally:
        close()
    return Packing(doc)


def _pack_signature() -> inspect.Signature:
    ps = [
        inspect.Parameter(
            row["keyword"],
            inspect.Parameter.KEYWORD_ONLY,
            default="auto" if row["auto"] else row["default"],
        )
        for row in _TABLE
    ]
    own = inspect.signature(pack).parameters
    ps += [own[k] for k in ("threads", "sort_period", "check", "progress")]
    return inspect.Signature(ps, return_annotation=Packing)


def _pack_doc() -> str:
    lines = [
        "Make one packing, as ``fbpack pack`` does with the same flags: the same",
        "defaults, domains and refusals, and a bit-identical packing for the same seed.",
        "",
        "The GIL is released while it packs (threads in Python can run several packings",
        "at once); Ctrl-C (KeyboardInterrupt) stops it within about a second.",
        "",
        "Args (every parameter of the kernel's table; None or left out: the default):",
    ]
    for row in _TABLE:
        lines.append(f"    {row['keyword']}: {row['help']} [default: {row['default_text']}]")
    lines += [
        "    threads: threads inside each iteration, an integer >= 1 (the packing is",
        "        bit-identical for any number; cpu_seconds sums all threads).",
        "    sort_period: re-sort the particles' storage every this many iterations (0:",
        "        never); changes the speed, never the packing (``--sort-period``).",
        "    check: also check the packing for overlaps over all N(N-1)/2 pairs (every",
        "        packing is checked through a fresh neighbour list anyway).",
        "    progress: None: a tqdm bar where tqdm is installed and standard error is a",
        "        terminal; True: a tqdm bar; False: nothing; a callable: called as",
        "        progress(iteration, eta_nom, eta_act) about ten times a second (an",
        "        exception it raises stops the packing and propagates).",
        "",
        "Returns:",
        "    The Packing (numpy arrays centers, axes, diameters, lengths, species; box,",
        "    phi, nematic_s, iterations; params, cpu_seconds, wall_seconds).",
        "",
        "Raises:",
        "    ValueError: a parameter is refused; the message names it and its domain, as",
        "        ``fbpack pack`` does (``invalid parameters: eps = 0.7 is out of range: ...``).",
        "    TypeError: an unknown keyword, or a value that is not a number or \"auto\".",
        "    MemoryError: the scene would not fit this machine's memory.",
        "    NoPacking: the run ended without a packing (the iteration limit, nothing",
        "        contracted, a non-finite density, a failed overlap check).",
        "    KeyboardInterrupt: Ctrl-C.",
    ]
    return "\n".join(lines)


pack.__signature__ = _pack_signature()  # type: ignore[attr-defined]
pack.__doc__ = _pack_doc()
