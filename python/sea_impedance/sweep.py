"""Sweeps of `sea-sim` scenarios from Python, in this process or on a Dask cluster.

A sweep spec (the TOML `sea-sim sweep --print-spec` writes) is planned into a
:class:`~sea_impedance.SweepPlan` whose runs are numbered ``0..len(plan)``, each run's CSV
record computed from its index alone. :func:`run` splits the indices into ranges of
``chunk`` runs, computes them here (``client=None``) or as Dask tasks, checks that every
index came back exactly once, and writes the header and the rows in index order, byte for
byte the file ``sea-sim sweep --spec SPEC.toml --out FILE.csv`` writes, through a temporary
file beside it renamed over it at the end.

Each Dask task is keyed by the spec's hash and its range (``pure=True``), so that a task run
again after its worker was lost is the same task, and its rows are not counted twice.

Command line::

    python -m sea_impedance.sweep SPEC.toml --out FILE.csv [--chunk N]
        [--scheduler ADDRESS | --local-cluster N]
"""

from __future__ import annotations

import argparse
import functools
import os
import sys
import tempfile
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Optional, Union

from ._native import Error, SweepPlan

if TYPE_CHECKING:
    from distributed import Client

__all__ = ["IncompleteSweep", "chunks", "run", "run_range", "main"]

Rows = list[tuple[int, list[str]]]
"""Rows of a sweep: each run's index and its CSV record."""


class IncompleteSweep(Error):
    """The rows gathered do not hold every run of the sweep exactly once (a run missing,
    given twice, or outside the sweep); nothing is written."""


@functools.lru_cache(maxsize=4)
def _plan(spec_text: str) -> SweepPlan:
    """The plan of `spec_text`, built once per process (a worker runs many ranges of it)."""
    return SweepPlan.from_toml(spec_text)


def run_range(spec_text: str, start: int, stop: int) -> Rows:
    """Runs ``start..stop`` (``stop`` excluded) of the sweep `spec_text`: the rows, in index
    order. The Dask task of :func:`run`; any process with `sea_impedance` can run it."""
    plan = _plan(spec_text)
    return [(i, plan.run(i)) for i in range(start, stop)]


def chunks(runs: int, chunk: int) -> list[tuple[int, int]]:
    """``0..runs`` cut into consecutive ranges ``(start, stop)`` of `chunk` runs (the last
    one shorter)."""
    if chunk < 1:
        raise ValueError(f"chunk must be at least 1, not {chunk}")
    return [(start, min(start + chunk, runs)) for start in range(0, runs, chunk)]


def _checked(plan: SweepPlan, rows: Iterable[Rows]) -> list[list[str]]:
    """The records of `rows` in index order, once every run of `plan` is there exactly once;
    :class:`IncompleteSweep` otherwise."""
    by_index: dict[int, list[str]] = {}
    for part in rows:
        for index, record in part:
            if index in by_index:
                raise IncompleteSweep(f"run {index} came back twice")
            if not 0 <= index < len(plan):
                raise IncompleteSweep(
                    f"run {index} is outside the sweep's {len(plan)} runs, 0..{len(plan)}"
                )
            by_index[index] = record
    missing = [i for i in range(len(plan)) if i not in by_index]
    if missing:
        raise IncompleteSweep(
            f"{len(missing)} of the sweep's {len(plan)} runs missing, the first {missing[0]}"
        )
    return [by_index[i] for i in range(len(plan))]


def _write_atomically(path: Path, text: str) -> None:
    """Writes `text` to `path` through a temporary file in the same folder, renamed over
    `path` once written and flushed to disk; the temporary file is removed on failure."""
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def _task_key(plan: SweepPlan, start: int, stop: int) -> str:
    """The Dask key of range ``start..stop`` of `plan`: the same for the same sweep and range,
    however often it is submitted."""
    return f"sea-sweep-{plan.spec_hash}-{start}-{stop}"


def _gather(
    client: Client, spec_text: str, plan: SweepPlan, ranges: Sequence[tuple[int, int]]
) -> list[Rows]:
    """The rows of `ranges` computed as Dask tasks on `client`."""
    futures = [
        client.submit(
            run_range, spec_text, start, stop, key=_task_key(plan, start, stop), pure=True
        )
        for start, stop in ranges
    ]
    return client.gather(futures)


def run(
    spec_text: str,
    out_path: Union[str, os.PathLike[str]],
    client: Optional[Client] = None,
    chunk: int = 16,
) -> Path:
    """Runs the sweep `spec_text` and writes its CSV to `out_path`, the same bytes as
    ``sea-sim sweep --spec``; returns the path.

    With ``client=None`` the runs are computed in this process, one after the other (each
    run's Rust code releases the GIL); with a :class:`distributed.Client`, as tasks of `chunk`
    runs each. A bad spec raises :class:`~sea_impedance.Error` before anything runs; rows
    that miss a run or hold one twice raise :class:`IncompleteSweep`; in either case
    `out_path` is left as it was.
    """
    out = Path(out_path)
    plan = _plan(spec_text)
    ranges = chunks(len(plan), chunk)
    if client is None:
        parts = [run_range(spec_text, start, stop) for start, stop in ranges]
    else:
        parts = _gather(client, spec_text, plan, ranges)
    _write_atomically(out, plan.csv(_checked(plan, parts)))
    return out


def main(argv: Optional[Sequence[str]] = None) -> int:
    """``python -m sea_impedance.sweep``: runs a spec file locally, on a new
    :class:`distributed.LocalCluster` of N worker processes, or on a running scheduler."""
    parser = argparse.ArgumentParser(
        prog="python -m sea_impedance.sweep",
        description="Run a sea-sim sweep spec (sea-sim sweep --print-spec) and write its CSV.",
    )
    parser.add_argument("spec", type=Path, help="the sweep spec (TOML)")
    parser.add_argument("--out", type=Path, required=True, help="the CSV file to write")
    parser.add_argument("--chunk", type=int, default=16, help="runs per task (default 16)")
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--scheduler", metavar="ADDRESS", help="a Dask scheduler's address")
    where.add_argument(
        "--local-cluster", metavar="N", type=int, help="a local Dask cluster of N worker processes"
    )
    args = parser.parse_args(argv)
    try:
        spec_text = args.spec.read_text(encoding="utf-8")
        if args.scheduler is None and args.local_cluster is None:
            run(spec_text, args.out, chunk=args.chunk)
        else:
            from distributed import Client, LocalCluster

            if args.scheduler is not None:
                with Client(args.scheduler) as client:
                    run(spec_text, args.out, client, args.chunk)
            else:
                with LocalCluster(
                    n_workers=args.local_cluster, threads_per_worker=1, processes=True
                ) as cluster, Client(cluster) as client:
                    run(spec_text, args.out, client, args.chunk)
    except (OSError, ValueError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    # The imported module's `main`, so that the tasks submitted name
    # `sea_impedance.sweep.run_range`, which a worker imports, not this `__main__`'s copy.
    from sea_impedance.sweep import main as imported_main

    sys.exit(imported_main())
