"""DEM benchmarks (``python benchmarks/run.py dem``).

1. Overhead of camber's driver: atom-steps per second of the shear stage through
   :func:`camber.dem.shear.run_shear` (block by block from Python, sampling, extraction) against
   the same LAMMPS input run bare (one ``run`` of all the steps), in the same process, best of
   ``REPEATS``. camber's overhead = 1 − camber rate / bare rate (target ≤ 5 %).
2. Speed-up of a 4-point shear study on 2 Dask workers against 1 worker (target ≥ 1.7×; needs
   2 free cores: on a shared machine the ratio measures the load, not camber), for a small
   study (250 spheres, strain 0.64) and a larger one (1000 spheres, strain 2); the cluster is
   started and its workers warmed up before the clock starts (the start-up is printed apart).

Environment: ``CAMBER_BENCH_DEM_PARTICLES`` (default 1000), ``CAMBER_BENCH_DEM_SWEEP=0`` to
skip part 2.
"""

from __future__ import annotations

import os
import tempfile
import time

from camber.dem.lammps_engine import new_lammps
from camber.dem.shear import ShearParameters, run_shear, shear_input, shear_stage_input

REPEATS = 2


def bare_shear_seconds(params: ShearParameters) -> float:
    """Wall time of the shear stage run bare: the same commands, one ``run`` of all steps."""
    lmp = new_lammps()
    try:
        lmp.commands_list(shear_input(params))
        boxlo, boxhi, *_ = lmp.extract_box()
        lmp.commands_list(shear_stage_input(params, boxhi[1] - boxlo[1]))
        started = time.perf_counter()
        lmp.command(f"run {params.blocks * params.block_steps}")
        return time.perf_counter() - started
    finally:
        lmp.close()


def overhead(particles: int) -> dict:
    params = ShearParameters(inertial_number=0.2, particles=particles, strain=1.0,
                             compression_time=5.0)
    atom_steps = particles * params.blocks * params.block_steps
    camber_t, bare_t = [], []
    for _ in range(REPEATS):
        bare_t.append(bare_shear_seconds(params))
        camber_t.append(run_shear(params).shear_seconds)
    camber_rate, bare_rate = atom_steps / min(camber_t), atom_steps / min(bare_t)
    return {"particles": particles, "block_steps": params.block_steps,
            "camber_rate": camber_rate, "bare_rate": bare_rate,
            "overhead": 1.0 - camber_rate / bare_rate}


def _study(particles: int, strain: float, inertial_numbers: str) -> str:
    return ('model = "dem-shear"\n[base]\n'
            f"particles = {particles}\nstrain = {strain}\nblock_strain = 0.02\n"
            f"compression_time = 5.0\n[sweep]\ninertial_number = [{inertial_numbers}]\n")


def sweep_speedup(particles: int, strain: float = 0.64) -> dict:
    """Wall time of the 4-point study (I = 0.1, 0.2, 0.3, 0.4) on 1 and on 2 workers, with the
    cluster started and every worker warmed up by a 50-sphere run first (as in
    bench_sweep.py: the start-up is reported apart, ``startup``), and their ratio. The runs
    last ∝ 1/I at a fixed strain, so 2 workers can at best divide the shear time by 1.92
    (10 | 5 + 3.3 + 2.5)."""
    from bench_sweep import warm_workers
    from distributed import Client

    from camber.sweeps import parse_spec, run_sweep
    from camber.sweeps.engine import local_cluster

    spec = parse_spec(_study(particles, strain, "0.1, 0.2, 0.3, 0.4"))
    warm = parse_spec(_study(50, 0.64, "0.4"))
    seconds, startup = {}, {}
    for workers in (1, 2):
        started = time.perf_counter()
        with local_cluster(workers) as cluster, Client(cluster) as client:
            warm_workers(client, warm)
            startup[workers] = time.perf_counter() - started
            with tempfile.TemporaryDirectory() as folder:
                started = time.perf_counter()
                run_sweep(spec, folder, client=client, progress=False, batch_size=1)
                seconds[workers] = time.perf_counter() - started
    return {"one_worker": seconds[1], "two_workers": seconds[2],
            "speedup": seconds[1] / seconds[2], "startup": startup}


def main() -> None:
    particles = int(os.environ.get("CAMBER_BENCH_DEM_PARTICLES", "1000"))
    r = overhead(particles)
    print(f"dem shear, {r['particles']} spheres, I = 0.2, {r['block_steps']} steps per block: "
          f"camber {r['camber_rate']:.3e} atom-steps/s, bare LAMMPS {r['bare_rate']:.3e} "
          f"atom-steps/s; camber's overhead {100 * r['overhead']:.1f} % (target <= 5 %)")
    if os.environ.get("CAMBER_BENCH_DEM_SWEEP", "1") != "0":
        for spheres, strain in ((250, 0.64), (1000, 2.0)):
            s = sweep_speedup(spheres, strain)
            print(f"4-point dem-shear sweep ({spheres} spheres, strain {strain:g}): 1 worker "
                  f"{s['one_worker']:.1f} s, 2 workers {s['two_workers']:.1f} s, speed-up "
                  f"{s['speedup']:.2f}x (target >= 1.7x on 2 free cores); cluster start "
                  f"and warm-up {s['startup'][1]:.1f} s and {s['startup'][2]:.1f} s (not timed)")


if __name__ == "__main__":
    main()
