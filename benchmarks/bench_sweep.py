"""Throughput of ``camber sweep``: cases per second with 1 and 2 Dask workers, and the engine's
per-case overhead against a plain serial loop over the same cases.

For each model (the thin-layer model; the section model when registered) the same spec is run
(a) as a plain loop ``MODEL.solve(config)`` in this process, nothing written, (b) as that loop
plus the per-case NetCDF write of the store, and (c) through :func:`camber.sweeps.run_sweep` on a
LocalCluster of 1 and of 2 worker processes (one thread each; cluster start-up and the workers'
first call, which lambdifies the SymPy expressions, are excluded: each worker is warmed up
first). Reported: cases/s, the speed-up 2 vs 1 worker, and the overhead per case
(engine with 1 worker − plain loop) / cases. The target: speed-up >= 1.7x for the section
sweep (its cases are heavy enough for the overhead to vanish); the thin-layer cases take well
under a millisecond, so there the overhead dominates and the speed-up shows its cost.
Run: ``python benchmarks/run.py sweep``.
"""

from __future__ import annotations

import shutil
import tempfile
import time
from pathlib import Path

THIN_LAYER = '''model = "thin-layer"
description = "benchmark: thin-layer sweep over N2 and alpha"
[base]
{base}
[sweep]
n2 = {{from = -0.4, to = -0.01, steps = 10}}
alpha = {{from = 0.5, to = 3.0, steps = 20}}
'''


def _specs():
    from camber.sweeps import MODELS, parse_spec
    from camber.sweeps.models import thin_layer

    specs = {"thin-layer": parse_spec(THIN_LAYER.format(base=thin_layer.BENCHMARK_BASE))}
    if "section" in MODELS:
        from camber.sweeps.models import section

        specs["section"] = parse_spec(section.BENCHMARK_SPEC)
    return specs


def warm_workers(client, spec) -> None:
    """Run one case on every worker so that one-off start-up costs are not timed."""
    from camber.sweeps import solve_case

    first = spec.cases()[0]
    with tempfile.TemporaryDirectory() as tmp:
        from camber.sweeps.store import CaseStore

        CaseStore(tmp).cases.mkdir()
        for i, worker in enumerate(client.scheduler_info()["workers"]):
            status = client.submit(solve_case, spec.model, first.config, f"warm{i}", tmp, {},
                                   workers=[worker], pure=False).result()
            assert status[1] == "finished", status


def _best_of(fn, repeats: int):
    best = None
    for _ in range(repeats):
        t0 = time.perf_counter()
        value = fn()
        elapsed = time.perf_counter() - t0
        if best is None or elapsed < best[0]:
            best = (elapsed, value)
    return best


_LOOP = "total = 0\nfor i in range({n}):\n    total += i * i"


def machine_scaling(n: int = 10_000_000) -> float:
    """How much faster 2 processes run 2 pure-Python loops than 1 does (2.0 on 2 free cores).

    Each loop runs in its own ``python -c`` (interpreter start-up included, ~2 % of the time).
    """
    import subprocess
    import sys

    command = [sys.executable, "-c", _LOOP.format(n=n)]

    def run(count: int) -> float:
        t0 = time.perf_counter()
        for p in [subprocess.Popen(command) for _ in range(count)]:
            p.wait()
        return time.perf_counter() - t0

    return 2 * min(run(1) for _ in range(2)) / min(run(2) for _ in range(2))


def main(repeats: int = 3) -> dict:
    import os

    print(f"load average before: {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs "
          f"(best of {repeats} runs each)")
    scaling = machine_scaling()
    print(f"machine: 2 processes run a pure-Python loop {scaling:.2f}x faster than 1 (the ceiling "
          "of any 2-worker speed-up here)")
    results = {name: _bench_model(name, spec, repeats) for name, spec in _specs().items()}
    results["machine_scaling"] = scaling
    print(f"load average after: {os.getloadavg()[0]:.1f}")
    return results


def _bench_model(name: str, spec, repeats: int) -> dict:
    from distributed import Client

    from camber.sweeps import run_sweep
    from camber.sweeps.engine import local_cluster
    from camber.sweeps.store import CaseStore

    cases = spec.cases()
    n = len(cases)
    spec.model.solve(cases[0].config)  # warm this process too

    def plain_loop():
        for case in cases:
            spec.model.solve(case.config)

    def stored_loop():
        with tempfile.TemporaryDirectory() as tmp:
            store = CaseStore(tmp)
            store.cases.mkdir()
            for case in cases:
                store.write_finished(case.case_id, spec.model.solve(case.config), {})

    plain, _ = _best_of(plain_loop, repeats)
    stored, _ = _best_of(stored_loop, repeats)
    timings, worker_time = {}, {}
    for workers in (1, 2):
        with local_cluster(workers) as cluster, Client(cluster) as client:
            warm_workers(client, spec)

            def engine():
                out = Path(tempfile.mkdtemp()) / "results"
                try:
                    result = run_sweep(spec, out, client=client, progress=False)
                finally:
                    shutil.rmtree(out.parent)
                assert result.finished == n, (result.failed, result.failures[:1])
                return result.case_seconds

            timings[workers], worker_time[workers] = _best_of(engine, repeats)
    speed_up = timings[1] / timings[2]
    overhead = (timings[1] - plain) / n
    print(f"{name}: {n} cases")
    for label, seconds in (("plain serial loop:", plain), ("loop + per-case NetCDF:", stored)):
        print(f"  {label:27s} {n / seconds:9.1f} cases/s  ({seconds / n * 1e3:.3f} ms/case)")
    for workers in (1, 2):
        print(f"  run_sweep, {workers} worker(s):     {n / timings[workers]:9.1f} cases/s"
              f"  ({timings[workers] / n * 1e3:.3f} ms/case wall, incl. assembly; "
              f"{worker_time[workers] / n * 1e3:.3f} ms/case on the workers)")
    print(f"  speed-up 2 vs 1 worker:     {speed_up:9.2f}x"
          + ("  (target >= 1.7x)" if name == "section" else ""))
    print(f"  engine overhead per case:   {overhead * 1e3:9.3f} ms  (1 worker vs plain loop; "
          f"of which the case file {(stored - plain) / n * 1e3:.3f} ms)")
    efficiency = worker_time[2] / (2 * timings[2])
    inflation = worker_time[2] / worker_time[1]
    print(f"  2-worker busy fraction:     {efficiency:9.2f}   (sum of case times / (2 x wall): "
          "the engine keeps both workers busy when near 1)")
    print(f"  case time, 2 vs 1 worker:   {inflation:9.2f}x  (> 1: the two workers did not get two "
          "free cores; the speed-up is then capped near 2 / this)")
    return {"cases": n, "plain_s": plain, "stored_s": stored,
            "one_worker_s": timings[1], "two_workers_s": timings[2],
            "speed_up": speed_up, "overhead_per_case_s": overhead,
            "busy_fraction_2": efficiency, "case_time_inflation_2": inflation}


if __name__ == "__main__":
    main()
