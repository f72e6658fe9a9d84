"""Process CPU ms per tick of the whole model (``Trial.tick``), best of 3 fresh trials:
10 warm-up ticks, then 50 timed ticks, as ``swarm-mj bench --only model`` runs them.
CPU time is steadier than wall time on a shared machine.

    python scripts/tick_cpu_ms.py LABEL FIDELITY N

Run it from the root of the tree to measure (the tree's own package is imported), and
alternate two trees to compare them.
"""

import sys
import time

from swarm_mj.commands.bench import model_trial


def main() -> None:
    label, fidelity, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
    best = float("inf")
    for _ in range(3):
        trial, _ = model_trial(n, overrides=(f"world.fidelity={fidelity}",))
        for _ in range(10):
            trial.tick()
        c0 = time.process_time()
        for _ in range(50):
            trial.tick()
        best = min(best, (time.process_time() - c0) / 50 * 1e3)
    print(label, fidelity, n, f"{best:.3f}")


if __name__ == "__main__":
    main()
