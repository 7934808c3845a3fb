"""The native part of fbpack (a Rust extension); use the functions of ``fbpack``."""

from os import PathLike
from typing import Any, Callable, Dict, List, Optional, Union

import numpy as np

__version__: str
DEFAULT_SORT_PERIOD: int

class NoPacking(RuntimeError):
    """A run ended without a packing to report."""

class DatabaseError(RuntimeError):
    """A results database refused a request."""

class Document:
    """A packing file's document."""

    @property
    def source(self) -> str: ...
    @property
    def info(self) -> Optional[str]: ...
    def arrays(self) -> Dict[str, np.ndarray]: ...
    def header_json(self) -> str: ...
    def __len__(self) -> int: ...
    def to_json(self) -> bytes: ...
    def save(self, path: Union[str, PathLike[str]]) -> None: ...
    def save_xyz(self, path: Union[str, PathLike[str]]) -> None: ...
    def analyze(
        self,
        gaps: Optional[List[float]] = None,
        bins: int = 200,
        r_max: Optional[float] = None,
        nematic_radius: Optional[float] = None,
    ) -> str: ...

class Database:
    """A results database."""

    def __init__(self, path: Union[str, PathLike[str]]) -> None: ...
    @property
    def path(self) -> str: ...
    def studies(self) -> List[str]: ...
    def status_json(self) -> str: ...
    def query_json(
        self,
        study: Optional[str] = None,
        by: Optional[List[str]] = None,
        conditions: List[str] = ...,
    ) -> str: ...
    def jobs_json(self, study: Optional[str] = None, conditions: List[str] = ...) -> str: ...
    def packing(self, job: str) -> Document: ...

def load(path: Union[str, PathLike[str]]) -> Document: ...
def param_table() -> List[Dict[str, Any]]: ...
def resolve(**kwargs: Any) -> str: ...
def pack(
    settings: Dict[str, Any],
    threads: int = 1,
    sort_period: int = ...,
    check: bool = False,
    progress: Optional[Callable[[int, float, float], Any]] = None,
) -> Document: ...
def run(
    sweep: Union[str, PathLike[str]],
    db: Union[str, PathLike[str]],
    jobs: Optional[int] = None,
    checkpoint_every: float = 30.0,
    threads_per_job: int = 1,
    tail_threads: bool = False,
    check_all_pairs: bool = False,
    progress: Optional[Callable[[Dict[str, Any]], Any]] = None,
) -> str: ...
