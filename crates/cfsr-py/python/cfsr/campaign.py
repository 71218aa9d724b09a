"""Monte Carlo campaigns from Python: locally on all cores, or on a Dask cluster.

A campaign file (docs/campaigns.md) describes a scenario, a run count, a seed and the
dispersions. Every run is sampled and flown by the Rust core: run ``i`` depends only on the
campaign and ``i``, so the rows are the same whatever the executor, the chunking or the worker
count. This module only splits the run indices ``[0, runs)`` into chunks, runs each chunk with
the GIL released and assembles the rows in run order.

>>> import cfsr.campaign
>>> rows = cfsr.campaign.run("examples/campaigns/capture_dispersions.toml")  # all local cores
>>> from dask.distributed import Client
>>> rows = cfsr.campaign.run("capture_dispersions.toml", client=Client("tcp://head:8786"), out="results")

Needs the optional dependencies of ``pip install cfsr[campaign]`` (pandas, pyarrow and, for a
cluster, ``dask[distributed]``).
"""

from __future__ import annotations

import concurrent.futures
import hashlib
import os
from pathlib import Path
from typing import Any, Callable, Dict, Iterator, List, Optional, Tuple, Union

from . import _cfsr

__all__ = ["Campaign", "run", "run_chunk", "default_chunk"]

#: Runs per chunk at most by default. The Dask overhead of a chunk is t_task / (chunk * t_run);
#: benches/campaign.py measures both (docs/campaigns.md#scaling-to-a-cluster): for the default
#: scenario it stays far below 5 % even at one run per chunk.
MAX_DEFAULT_CHUNK = 16
#: Chunks per worker at least by default, so that a slow or lost chunk does not idle the others.
CHUNKS_PER_WORKER = 4


class Campaign:
    """A campaign file or text, validated by the Rust core.

    ``source`` is a path (``str`` without a newline or ``os.PathLike``) or the TOML text itself
    (a ``str`` holding a newline). A relative scenario path in the campaign resolves against
    the file's directory, or against ``base_dir`` (default: the current directory) for text.
    Raises ``ValueError`` naming the offending key for an invalid campaign, ``OSError`` when
    the file cannot be read.
    """

    def __init__(self, source: Union[str, "os.PathLike[str]"], base_dir: Optional[Union[str, "os.PathLike[str]"]] = None):
        self.path: Optional[Path] = None
        if isinstance(source, str) and "\n" in source:
            self.text = source
            self.base_dir = str(Path(base_dir if base_dir is not None else os.getcwd()).resolve())
        else:
            path = Path(source)
            self.path = path
            self.text = path.read_text(encoding="utf-8")
            self.base_dir = str((Path(base_dir) if base_dir is not None else path.parent).resolve())
        self.runs: int = _cfsr.campaign_runs(self.text, self.base_dir)
        self.columns: List[Tuple[str, str]] = _cfsr.campaign_columns(self.text, self.base_dir)

    def materialize(self, index: int) -> str:
        """The complete scenario TOML of run ``index`` (``cfsr run`` of it reproduces the row)."""
        return _cfsr.campaign_materialize(self.text, self.base_dir, index)

    def key(self) -> str:
        """A digest of the campaign text and base directory: names its Dask tasks."""
        return hashlib.sha256(f"{self.base_dir}\0{self.text}".encode()).hexdigest()[:16]

    def chunks(self, chunk: int) -> List[Tuple[int, int]]:
        """The run ranges ``[start, stop)`` of ``chunk`` runs each (the last one shorter)."""
        if chunk < 1:
            raise ValueError(f"`chunk` must be at least 1, got {chunk}")
        return [(s, min(s + chunk, self.runs)) for s in range(0, self.runs, chunk)]


def run_chunk(text: str, base_dir: str, start: int, stop: int) -> bytes:
    """Runs ``[start, stop)`` of the campaign ``text`` with the GIL released; returns its rows
    as a campaign part: the bytes of a Parquet table (``runs.parquet``'s columns) with the
    campaign identity and the row checksum in its footer, read with
    ``pyarrow.parquet.read_table(pyarrow.BufferReader(part))``. A pure function of its
    arguments: the Dask task of one chunk, recomputed as is on another worker if its worker is
    lost; its bytes are stored unchanged in the output directory."""
    return _cfsr.campaign_part(text, base_dir, start, stop)


def default_chunk(runs: int, workers: int) -> int:
    """The default chunk size: at most ``MAX_DEFAULT_CHUNK`` runs and at least
    ``CHUNKS_PER_WORKER`` chunks per worker (at least one run)."""
    per_worker = -(-runs // max(1, workers * CHUNKS_PER_WORKER))
    return max(1, min(MAX_DEFAULT_CHUNK, per_worker))


def _local_workers() -> int:
    """Logical cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        return os.cpu_count() or 1


def _dask_workers(client: Any) -> int:
    """Worker threads of the cluster behind ``client`` (at least 1)."""
    info = client.scheduler_info()
    return max(1, sum(w.get("nthreads", 1) for w in info.get("workers", {}).values()))


def _local_results(campaign: Campaign, ranges: List[Tuple[int, int]], workers: int) -> Iterator[Tuple[int, bytes]]:
    """Chunks on a thread pool of ``workers`` threads (each chunk releases the GIL), yielded as
    they finish; closing the generator cancels the chunks not started."""
    pool = concurrent.futures.ThreadPoolExecutor(max_workers=workers)
    try:
        futures = {pool.submit(run_chunk, campaign.text, campaign.base_dir, s, e): s for s, e in ranges}
        for future in concurrent.futures.as_completed(futures):
            yield futures[future], future.result()
    finally:
        pool.shutdown(wait=False, cancel_futures=True)


def _dask_results(campaign: Campaign, ranges: List[Tuple[int, int]], client: Any) -> Iterator[Tuple[int, bytes]]:
    """Chunks as Dask tasks on ``client``'s cluster, yielded as they finish. Each task is a
    pure function of (campaign text, base directory, start, stop) with a deterministic key,
    so the scheduler recomputes the chunk of a lost worker elsewhere and a chunk is never
    counted twice."""
    from dask.distributed import as_completed

    key = campaign.key()
    futures = [
        client.submit(run_chunk, campaign.text, campaign.base_dir, s, e, key=f"cfsr-campaign-{key}-{s}-{e}", pure=True)
        for s, e in ranges
    ]
    starts = {f.key: s for f, (s, _) in zip(futures, ranges)}
    finished = as_completed(futures)
    del futures  # `finished` holds each future until its chunk is consumed, then it is released
    for future in finished:
        yield starts[future.key], future.result()
        future.release()


def _checked_campaign(campaign: Any) -> Campaign:
    """``campaign`` as a ``Campaign``: a path, TOML text or a ``Campaign``; ``TypeError`` else."""
    if isinstance(campaign, Campaign):
        return campaign
    if isinstance(campaign, (str, os.PathLike)):
        return Campaign(campaign)
    raise TypeError(
        "`campaign` must be a campaign file path (str or os.PathLike), its TOML text (a str holding "
        f"a newline) or a cfsr.campaign.Campaign, got {type(campaign).__name__}"
    )


def _checked_client(client: Any) -> Tuple[Any, bool]:
    """The Dask client of ``client`` (``None``, a ``Client``, or a scheduler address such as
    ``"tcp://head:8786"``, connected here) and whether it was connected here."""
    if client is None:
        return None, False
    if isinstance(client, str):
        from dask.distributed import Client

        return Client(client), True
    if not (hasattr(client, "submit") and hasattr(client, "scheduler_info")):
        raise TypeError(
            "`client` must be None (threads here), a dask.distributed.Client or a scheduler "
            f"address such as 'tcp://head:8786', got {type(client).__name__}"
        )
    return client, False


def run(
    campaign: Union[str, "os.PathLike[str]", Campaign],
    client: Any = None,
    out: Optional[Union[str, "os.PathLike[str]"]] = None,
    chunk: Optional[int] = None,
    workers: Optional[int] = None,
    progress: Optional[Callable[[int, int], None]] = None,
    resume: bool = False,
) -> Any:
    """Runs every run of ``campaign`` and returns one row per run, in run order, as a
    ``pandas.DataFrame`` with the columns of ``runs.parquet`` (docs/campaigns.md).

    * ``campaign``: a campaign file path, its TOML text or a ``Campaign``;
    * ``client``: a ``dask.distributed.Client`` or a scheduler address (``"tcp://head:8786"``):
      every chunk is a Dask task on its cluster (``LocalCluster``, ``SLURMCluster``,
      ``KubeCluster``, ...); None: threads on this machine (``workers``, default all cores),
      each chunk with the GIL released;
    * ``out``: a directory, owned by this call (locked) until it returns: every chunk's part is
      stored there as it finishes, checked, and merged in run order at the end into
      ``runs.parquet``, ``summary.json`` and ``report.html`` by the code of
      ``cfsr campaign --out``; the rows returned are then those of ``runs.parquet``;
    * ``resume``: with ``out``, keep the runs of the same campaign already there and fly only
      the chunks with a run missing (a directory of another campaign is refused);
    * ``chunk``: runs per chunk (default ``default_chunk(runs, workers)``);
    * ``progress``: called as ``progress(runs_done, runs)`` after each chunk.

    The rows equal those of ``cfsr campaign`` bit for bit, except ``wall_s``.
    """
    import pandas as pd
    import pyarrow as pa
    import pyarrow.parquet as pq

    if progress is not None and not callable(progress):
        raise TypeError(f"`progress` must be callable as progress(runs_done, runs), got {type(progress).__name__}")
    if chunk is not None and (isinstance(chunk, bool) or not isinstance(chunk, int) or chunk < 1):
        raise ValueError(f"`chunk` must be a whole number of at least 1, got {chunk!r}")
    if resume and out is None:
        raise ValueError("`resume` needs `out`, the directory to resume")
    campaign = _checked_campaign(campaign)
    if client is None:
        n_workers = workers if workers is not None else _local_workers()
        if n_workers < 1:
            raise ValueError(f"`workers` must be at least 1, got {n_workers}")
    elif workers is not None:
        raise ValueError("`workers` is for the local executor; a Dask cluster sets its own")
    client, connected = _checked_client(client)
    output = None
    try:
        if out is not None:
            path = str(campaign.path) if campaign.path is not None else None
            output = _cfsr.CampaignOutput(campaign.text, campaign.base_dir, str(out), path, resume)
        if client is not None:
            n_workers = _dask_workers(client)
        size = chunk if chunk is not None else default_chunk(campaign.runs, n_workers)
        ranges = campaign.chunks(size)
        if output is not None and resume:
            ranges = [(s, e) for s, e in ranges if not all(output.is_written(i) for i in range(s, e))]
        stops = dict(ranges)
        total = sum(e - s for s, e in ranges)
        results = _local_results(campaign, ranges, n_workers) if client is None else _dask_results(campaign, ranges, client)
        tables: Dict[int, Any] = {}
        done = 0
        try:
            for start, part in results:
                if start in tables:  # a chunk is a pure function: a second copy is the same rows
                    continue
                tables[start] = pq.read_table(pa.BufferReader(part))
                if output is not None:
                    output.add_part(part)
                done += stops[start] - start
                if progress is not None:
                    progress(done, total)
        finally:
            results.close()
        if output is not None:
            output.finish()
    finally:
        if output is not None:
            output.close()  # stopped early: the parts stay for a resume, the lock is released
        if connected:
            client.close()
    if output is not None:
        return pd.DataFrame(pq.read_table(str(Path(out) / "runs.parquet")).to_pandas())
    return pd.DataFrame(pa.concat_tables([tables[s] for s, _ in ranges]).to_pandas())
