"""A case that kills its Dask worker is recorded as failed (KilledWorker); the others finish,
including those queued behind it in the same Dask task (they are run again, each on its own).

Own cluster with ``allowed-failures = 0`` (Dask would otherwise retry the task on restarted
workers three times), so that this test does not disturb the shared cluster. It has two
workers: the cases run again after the death go to the worker that is still alive, so the
outcome does not depend on how long the nanny takes to start a new worker process on a loaded
machine (with one worker, every later case waited for that restart: the test depended on it).
A hang fails the test (timeout) instead of stopping the run.
"""

import logging

import pytest

from camber.sweeps import parse_spec, run_sweep

pytestmark = pytest.mark.unit

SPEC = '''model = "tests.sweeps.toy_model:MODEL"
[base]
crash_at = 3.0
[sweep]
a = [1.0, 2.0, 3.0, 4.0, 5.0]
'''


@pytest.mark.timeout(900)
def test_a_case_that_kills_its_worker_is_a_failed_case(tmp_path):
    dask = pytest.importorskip("dask")
    distributed = pytest.importorskip("distributed")
    from camber.sweeps.engine import local_cluster

    with dask.config.set({"distributed.scheduler.allowed-failures": 0}):
        cluster = local_cluster(2, silence_logs=logging.CRITICAL)
        with cluster, distributed.Client(cluster) as client:
            result = run_sweep(parse_spec(SPEC), tmp_path / "r", client=client, progress=False,
                               batch_size=5)  # all five in one task
    ds = result.dataset
    assert list(ds["status"].values) == ["finished", "finished", "failed", "finished", "finished"]
    assert ds["error"].values[2].startswith("KilledWorker")
    assert [f[1] for f in result.failures] == [{"a": 3.0}]
    assert (result.computed, result.finished, result.failed) == (5, 4, 1)
