"""Progress for :func:`fbpack.pack` and :func:`fbpack.run`: a tqdm bar where tqdm is
installed (and standard error is a terminal, unless asked for), or a callback."""

from __future__ import annotations

import sys
from typing import Any, Callable, Optional, Union

Progress = Union[None, bool, Callable[..., Any]]


def _tqdm(required: bool) -> Optional[Any]:
    try:
        from tqdm.auto import tqdm  # noqa: PLC0415
    except ImportError:
        if required:
            raise ImportError("progress=True needs tqdm: pip install tqdm") from None
        return None
    return tqdm


def bar(progress: Progress) -> Optional[Any]:
    """The tqdm class to draw with: for ``progress=True``, or for ``None`` where tqdm is
    installed and standard error is a terminal; else None."""
    if progress is True:
        return _tqdm(True)
    if progress is None:
        isatty = getattr(sys.stderr, "isatty", None)
        return _tqdm(False) if isatty is not None and isatty() else None
    return None


def pack_hook(progress: Progress) -> "tuple[Optional[Callable[..., Any]], Callable[[], None]]":
    """The native progress callback of one packing, and what closes its bar."""
    if callable(progress) and progress is not True:
        return progress, lambda: None
    tqdm = bar(progress)
    if tqdm is None:
        return None, lambda: None
    b = tqdm(desc="packing", unit=" it", total=None, leave=False)

    def hook(iteration: int, eta_nom: float, eta_act: float) -> None:
        b.update(iteration - b.n)
        b.set_postfix(eta_nom=f"{eta_nom:.5f}", eta_act=f"{eta_act:.5f}", refresh=False)

    return hook, b.close


def run_hook(progress: Progress) -> "tuple[Optional[Callable[..., Any]], Callable[[], None]]":
    """The native event callback of a study run, and what closes its bar."""
    if callable(progress) and progress is not True:
        return progress, lambda: None
    tqdm = bar(progress)
    if tqdm is None:
        return None, lambda: None
    state = {"bar": None, "failed": 0}

    def hook(event: dict) -> None:
        kind = event["event"]
        if kind == "begin":
            state["bar"] = tqdm(desc=event["study"], unit=" jobs", total=event["todo"])
            return
        b = state["bar"]
        if b is None:
            return
        if kind in ("finished", "failed"):
            state["failed"] += kind == "failed"
            b.update(1)
            b.set_postfix(failed=state["failed"], refresh=False)

    def close() -> None:
        if state["bar"] is not None:
            state["bar"].close()

    return hook, close
