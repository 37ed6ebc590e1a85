"""Sweeps from Python (`sea_impedance.sweep`): locally, on a Dask LocalCluster, with a worker
killed mid-sweep and from the command line (in this process, on a running scheduler and on a
LocalCluster of its own), each file compared byte for byte with the one
`sea-sim sweep --spec` writes of the same spec."""

import os
import signal
import subprocess
import sys
from pathlib import Path

import cloudpickle
import dask
import pytest
from distributed import Client, LocalCluster
from distributed.diagnostics.plugin import WorkerPlugin

import sea_impedance
from sea_impedance import sweep

# Two variants on three grid points, 0.1 s each: six runs, three tasks of two.
SPEC = """\
variants = ["model-consistent-rigid", "nn-consistent-sea"]
duration = 0.1

[scenario]
embedded = "paper"

[[grid]]
name = "k1"
values = [20.0, 30.0, 40.0]
"""
CHUNK = 2

# The plugin below is sent to the workers by value: they need not import this file.
cloudpickle.register_pickle_by_value(sys.modules[__name__])


@pytest.fixture(scope="module")
def reference(rust_programs, tmp_path_factory) -> bytes:
    """The CSV `sea-sim sweep --spec` writes of `SPEC`."""
    folder = tmp_path_factory.mktemp("reference")
    spec, out = folder / "spec.toml", folder / "sweep.csv"
    spec.write_text(SPEC)
    subprocess.run(
        [rust_programs["sea-sim"], "sweep", "--spec", spec, "--out", out], check=True
    )
    return out.read_bytes()


@pytest.fixture(scope="module")
def client():
    """A client of a LocalCluster of two single-threaded worker processes."""
    with LocalCluster(
        n_workers=2, processes=True, threads_per_worker=1, dashboard_address=":0"
    ) as cluster, Client(cluster) as c:
        yield c


def test_local_run_writes_the_rust_file(reference, tmp_path):
    """In this process: the file of `sea-sim sweep --spec`, and no temporary file left."""
    out = sweep.run(SPEC, tmp_path / "sweep.csv", chunk=CHUNK)
    assert out.read_bytes() == reference
    assert os.listdir(tmp_path) == ["sweep.csv"]


def test_dask_run_writes_the_rust_file(reference, client, tmp_path):
    """On two worker processes: the same file."""
    out = sweep.run(SPEC, tmp_path / "sweep.csv", client, chunk=CHUNK)
    assert out.read_bytes() == reference


class KillOnce(WorkerPlugin):
    """Kills its worker's process (SIGKILL) as the first sweep task starts executing, once
    in the whole cluster (a marker file remembers it), so that the nanny restarts the worker
    and the scheduler retries the tasks it held."""

    def __init__(self, marker: str):
        """`marker`: the file whose creation claims the one kill."""
        self.marker = marker

    def transition(self, key, start, finish, **kwargs):
        """Kills this process when a sweep task first starts executing."""
        if finish == "executing" and str(key).startswith("sea-sweep-"):
            try:
                os.close(os.open(self.marker, os.O_CREAT | os.O_EXCL | os.O_WRONLY))
            except FileExistsError:
                return
            os.kill(os.getpid(), signal.SIGKILL)


def test_a_killed_worker_loses_no_row(reference, tmp_path, monkeypatch):
    """A worker killed as it starts a task: the task runs again elsewhere, and the file is
    the same, renamed into place once, with no temporary file left."""
    marker = tmp_path / "killed"
    out_dir = tmp_path / "out"
    out_dir.mkdir()
    renames = []
    replace = os.replace

    def counted_replace(src, dst):
        renames.append(dst)
        replace(src, dst)

    monkeypatch.setattr(sweep.os, "replace", counted_replace)
    with dask.config.set({"distributed.scheduler.allowed-failures": 3}), LocalCluster(
        n_workers=2, processes=True, threads_per_worker=1, dashboard_address=":0"
    ) as cluster, Client(cluster) as c:
        c.register_plugin(KillOnce(str(marker)))
        out = sweep.run(SPEC, out_dir / "sweep.csv", c, chunk=CHUNK)
    assert marker.exists(), "no worker was killed"
    assert out.read_bytes() == reference
    assert renames == [out], "the file was not written exactly once"
    assert os.listdir(out_dir) == ["sweep.csv"]


def test_cli(reference, client, tmp_path):
    """`python -m sea_impedance.sweep`, in its own process and on a running scheduler."""
    spec = tmp_path / "spec.toml"
    spec.write_text(SPEC)
    for where in ([], ["--scheduler", client.scheduler.address]):
        out = tmp_path / "sweep.csv"
        done = subprocess.run(
            [sys.executable, "-m", "sea_impedance.sweep", spec, "--out", out, "--chunk", "4"]
            + where,
            capture_output=True,
            text=True,
        )
        assert done.returncode == 0, done.stderr
        assert out.read_bytes() == reference
        out.unlink()


def test_cli_local_cluster(reference, tmp_path):
    """`python -m sea_impedance.sweep --local-cluster 2`: a cluster of two worker processes of
    its own, started and stopped by the command, and the same file."""
    spec = tmp_path / "spec.toml"
    spec.write_text(SPEC)
    out = tmp_path / "sweep.csv"
    done = subprocess.run(
        [sys.executable, "-m", "sea_impedance.sweep", spec, "--out", out, "--chunk", str(CHUNK)]
        + ["--local-cluster", "2"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    assert out.read_bytes() == reference
    assert sorted(os.listdir(tmp_path)) == ["spec.toml", "sweep.csv"]


def test_cli_reports_a_bad_spec(tmp_path):
    """A bad spec: exit status 1, the Rust message on stderr, nothing written."""
    spec = tmp_path / "spec.toml"
    spec.write_text(SPEC.replace("k1", "no_such_parameter"))
    done = subprocess.run(
        [sys.executable, "-m", "sea_impedance.sweep", spec, "--out", tmp_path / "sweep.csv"],
        capture_output=True,
        text=True,
    )
    assert done.returncode == 1
    assert "no_such_parameter" in done.stderr
    assert not (tmp_path / "sweep.csv").exists()


def test_plan_errors_are_typed():
    """An unknown key and an index beyond the sweep raise `sea_impedance.Error`."""
    with pytest.raises(sea_impedance.Error, match="unknown_key"):
        sea_impedance.SweepPlan.from_toml(SPEC + "unknown_key = 1\n")
    plan = sea_impedance.SweepPlan.from_toml(SPEC)
    with pytest.raises(sea_impedance.Error, match="out of range"):
        plan.run(len(plan))


@pytest.mark.parametrize(
    ("rows", "message"),
    [
        ([(0, ["a"]), (0, ["a"])], "twice"),
        ([(0, ["a"])], "missing"),
        ([(7, ["a"])], "outside"),
    ],
)
def test_incomplete_rows_are_refused(rows, message, tmp_path, monkeypatch):
    """Rows that miss a run, hold one twice or one outside the sweep are refused, nothing
    written."""
    monkeypatch.setattr(sweep, "run_range", lambda spec_text, start, stop: rows)
    whole = len(sea_impedance.SweepPlan.from_toml(SPEC))
    with pytest.raises(sweep.IncompleteSweep, match=message):
        sweep.run(SPEC, tmp_path / "sweep.csv", chunk=whole)
    assert os.listdir(tmp_path) == []
