"""Resuming a sweep while writers of a killed run are still at work.

1. ``camber sweep --scheduler`` (a subprocess, a client of the shared Dask cluster) is killed
   with SIGKILL part-way. The cases its tasks were running go on to the end on the workers and
   write their files (orphaned writers), while the same spec is resumed at once from this
   process. Whatever the order in which the writers finish, every case ends finished, none is
   recorded as failed, and the results equal those of an uninterrupted run.
2. An orphaned writer held mid-write (its temporary file exists, owner-tagged with its live
   process id) while the sweep is resumed: the resume must not delete that temporary file, and
   when the writer goes on it keeps the case file the resume wrote (the same case, identified
   by its configuration) and removes its own temporary file.

No assertion depends on timing: the tests wait for states (files, lines on a pipe) with
generous timeouts.
"""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import xarray as xr

from camber.sweeps import CaseStore, parse_spec, run_sweep
from camber.sweeps.lock import LOCK_NAME
from tests.sweeps.test_interruption import REPO
from tests.sweeps.test_interruption import SPEC as INTERRUPTION_SPEC

# the shared Dask cluster of tests/sweeps (with `pytest -n 2 --dist loadgroup` one in all)
pytestmark = [pytest.mark.cli, pytest.mark.xdist_group("sweeps-dask-cluster")]

CASES = 8
SPEC = INTERRUPTION_SPEC.replace("interruption test", "orphaned-writer test").replace(
    "delay = 0.15", "delay = 0.4").replace("to = 16, steps = 16", f"to = {CASES}, steps = {CASES}")
#: generous: a loaded 2-core machine (waits end as soon as the state is reached)
WAIT = 180.0


def _env() -> dict:
    return {**os.environ, "PYTHONPATH": os.pathsep.join(
        [str(REPO), *filter(None, [os.environ.get("PYTHONPATH")])])}


def _wait_for(condition, what: str, process: subprocess.Popen | None = None) -> None:
    deadline = time.monotonic() + WAIT
    while not condition():
        if process is not None and process.poll() is not None:
            pytest.fail(f"the process ended (exit {process.returncode}) before {what}")
        if time.monotonic() > deadline:
            pytest.fail(f"no {what} within {WAIT:g} s")
        time.sleep(0.05)


def _no_failed_records(out: Path) -> list[str]:
    return sorted(p.name for p in (out / "cases").glob("*.failed.json"))


def test_resume_while_the_killed_run_s_tasks_still_write(tmp_path, dask_client):
    spec_file = tmp_path / "spec.toml"
    spec_file.write_text(SPEC)
    out = tmp_path / "killed"
    command = [sys.executable, "-c", "import sys; from camber.cli import main; "
               "sys.exit(main(sys.argv[1:]))", "sweep", str(spec_file), "--out", str(out),
               "--scheduler", dask_client.scheduler.address, "--quiet"]
    process = subprocess.Popen(command, env=_env(), cwd=tmp_path, stdout=subprocess.DEVNULL,
                               stderr=subprocess.PIPE)
    try:
        _wait_for(lambda: len(list((out / "cases").glob("*.nc"))) >= 2,
                  "two finished cases", process)
    finally:
        process.send_signal(signal.SIGKILL)  # the driver only: its running tasks go on
        _, stderr = process.communicate(timeout=WAIT)
    assert process.returncode == -signal.SIGKILL, stderr.decode()
    assert (out / LOCK_NAME).exists()  # the killed run's lock file (its flock died with it)

    spec = parse_spec(SPEC)
    resumed = run_sweep(spec, out, client=dask_client, progress=False)
    assert (resumed.finished, resumed.failed) == (CASES, 0), resumed.failures
    assert _no_failed_records(out) == []
    assert not (out / LOCK_NAME).exists()

    # an orphaned writer still at work removes its own temporary file when it ends (kept
    # meanwhile: its writer is alive); the case files stay complete and unchanged
    _wait_for(lambda: not list((out / "cases").glob(".*.tmp")), "temporary files removed")
    again = run_sweep(spec, out, client=dask_client, progress=False)
    assert (again.computed, again.finished, again.failed) == (0, CASES, 0)
    assert _no_failed_records(out) == []
    untouched = run_sweep(spec, tmp_path / "uninterrupted", client=dask_client, progress=False)
    xr.testing.assert_identical(again.dataset, untouched.dataset)
    xr.testing.assert_identical(resumed.dataset, untouched.dataset)


#: an orphaned writer of case K: the real CaseStore.write_finished, held after the temporary
#: file is written and before it is linked into place, until a line arrives on stdin
ORPHAN = r"""
import sys
import xarray as xr
from camber.sweeps import parse_spec
from camber.sweeps.store import CaseStore

spec_text, out, k = open(sys.argv[1]).read(), sys.argv[2], int(sys.argv[3])
case = parse_spec(spec_text).cases()[k]
result = parse_spec(spec_text).model.solve(case.config)
write = xr.Dataset.to_netcdf

def held(self, path=None, *args, **kwargs):
    written = write(self, path, *args, **kwargs)
    print(path, flush=True)          # the temporary file exists, with its owner tag
    sys.stdin.readline()             # held mid-write until the test lets it go on
    return written

xr.Dataset.to_netcdf = held
CaseStore(out).write_finished(case.case_id, result, {"model": "orphan"})
print("done", flush=True)
"""


def test_resume_keeps_a_live_writer_s_temporary_file(tmp_path, dask_client):
    spec_file = tmp_path / "spec.toml"
    spec_file.write_text(SPEC)
    spec = parse_spec(SPEC)
    out = tmp_path / "res"
    store = CaseStore(out)
    store.open_for(spec.text, spec.sweep_id)  # the folder of a run that was killed
    k = 3
    case_id = spec.cases()[k].case_id
    orphan = subprocess.Popen([sys.executable, "-c", ORPHAN, str(spec_file), str(out), str(k)],
                              env=_env(), stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                              text=True)
    try:
        line = orphan.stdout.readline().strip()  # blocks until the temporary file is written
        assert line, f"the orphaned writer ended (exit {orphan.poll()})"
        temporary = Path(line)
        assert temporary.exists() and temporary.parent == store.cases
        assert str(orphan.pid) in temporary.name  # owner-tagged: its writer is alive

        resumed = run_sweep(spec, out, client=dask_client, progress=False)
        assert (resumed.computed, resumed.finished, resumed.failed) == (CASES, CASES, 0)
        assert temporary.exists(), "the resume deleted a live writer's temporary file"
        assert _no_failed_records(out) == []
        written = store.read_finished(case_id)

        orphan.stdin.write("go\n")
        orphan.stdin.flush()
        assert orphan.stdout.readline().strip() == "done"
        assert orphan.wait(timeout=WAIT) == 0
    finally:
        if orphan.poll() is None:
            orphan.kill()
            orphan.wait()
    assert not temporary.exists()  # the writer removed its own temporary file
    xr.testing.assert_identical(store.read_finished(case_id), written)  # the file kept
    again = run_sweep(spec, out, client=dask_client, progress=False)
    assert (again.computed, again.finished, again.failed) == (0, CASES, 0)
    xr.testing.assert_identical(again.dataset, resumed.dataset)
