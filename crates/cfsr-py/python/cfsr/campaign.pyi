"""Type stubs of ``cfsr.campaign`` (campaigns on threads or a Dask cluster)."""

import os
from pathlib import Path
from typing import Any, Callable, List, Optional, Tuple, Union

__all__ = ["Campaign", "run", "run_chunk", "default_chunk"]

MAX_DEFAULT_CHUNK: int
CHUNKS_PER_WORKER: int

class Campaign:
    """A campaign file or text, validated by the Rust core."""

    path: Optional[Path]
    text: str
    base_dir: str
    runs: int
    columns: List[Tuple[str, str]]
    def __init__(self, source: Union[str, os.PathLike[str]], base_dir: Optional[Union[str, os.PathLike[str]]] = None) -> None: ...
    def materialize(self, index: int) -> str: ...
    def key(self) -> str: ...
    def chunks(self, chunk: int) -> List[Tuple[int, int]]: ...

def run_chunk(text: str, base_dir: str, start: int, stop: int) -> bytes: ...
def default_chunk(runs: int, workers: int) -> int: ...
def run(
    campaign: Union[str, os.PathLike[str], Campaign],
    client: Any = None,
    out: Optional[Union[str, os.PathLike[str]]] = None,
    chunk: Optional[int] = None,
    workers: Optional[int] = None,
    progress: Optional[Callable[[int, int], None]] = None,
    resume: bool = False,
) -> Any:
    """One row per run, in run order, as a pandas.DataFrame (columns of runs.parquet)."""
