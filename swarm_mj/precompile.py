"""Compile every numba kernel into its on-disk cache: ``python -m swarm_mj.precompile``.

The kernels (``cache=True``) compile on their first call and are cached beside their
modules; ``make run`` and ``make test`` run this during set-up, so that the first trial on a
fresh machine is not slowed by compiling (about 30 s on 2 cores). It ticks small trials that
reach every kernel: both fidelities, a flock large enough for the compiled Delaunay repair,
and a pushed object. Prints one line with the time it took.
"""

from __future__ import annotations

import time


def compile_all() -> float:
    """Tick the trials that reach every kernel; the seconds it took."""
    t0 = time.perf_counter()
    from swarm_mj import fpmath
    from swarm_mj.commands.bench import model_trial
    from swarm_mj.config import load_experiment
    from swarm_mj.sim import Trial

    fpmath.build_all()  # its compiled loops load on first call: compile (and cache) all

    trials = [model_trial(300, overrides=("world.fidelity=planar",))[0],
              model_trial(20, overrides=("world.fidelity=wheeled",))[0],
              Trial(load_experiment("experiments/push_box.toml"), 0)]
    for trial in trials:
        for _ in range(5):
            trial.tick()
    return time.perf_counter() - t0


def main() -> None:
    print(f"precompile: numba kernels compiled and cached in {compile_all():.1f} s", flush=True)


if __name__ == "__main__":
    main()
