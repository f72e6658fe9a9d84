"""``swarm-mj fingerprint``: one hash per fixed case, of the whole state after every tick.

The yardstick of a change that claims to keep results bit-identical: run it before and
after and compare the lines. Each case hashes, after every tick, the physics state
(``qpos``, ``qvel``), the growth state (:meth:`Growth.state_bytes`), the controller's state
(search modes, timers, patience), the radio floods (flags, calls), the local stop rule and
the faults, so that a difference anywhere in a trajectory shows even if the trial ends in
the same place. The cases (:data:`CASES`): the paper's four scenarios at seeds 0 and 1 in
both fidelities, ``morph_ring``, ``push_box``, ``move_creature``, a faulted Fig. 5 run with
repair, and three whole-model bench trials (1,000 robots x 60 ticks, 100 x 150 and
300 x 150, planar).

Each line: ``case  ticks  phenotype  sha256  golden``. The third column is the grown
structure's phenotype (``match`` = the target); the fifth compares the line with
``tests/golden/fingerprint.json`` (in a clone of the repository): ``same``, ``DIFFERS``, or
``-`` where the golden has no such case. The last line hashes all the lines above it and
says how many are the same as the golden; the command exits 1 when any differs (or when the
golden was written with other dependency versions, whose bits need not agree), so that
``make fingerprint`` fails on a change of results.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import platform
import sys
from dataclasses import dataclass
from pathlib import Path

#: The frozen fingerprint the suite checks (``tests/test_portable.py``), where there is one.
GOLDEN = Path(__file__).resolve().parents[2] / "tests" / "golden" / "fingerprint.json"

PAPER = ("fig4_creature", "fig5_creature", "fig5h_chain9", "fig5i_t3p6")


@dataclass(frozen=True)
class Case:
    """One fingerprint case: an experiment run to its stop rule (``ticks`` None) or a bench
    trial of ``robots`` robots ticked ``ticks`` times."""

    name: str
    experiment: str
    seed: int = 0
    overrides: tuple[str, ...] = ()
    robots: int | None = None
    ticks: int | None = None


def _cases() -> list[Case]:
    out = []
    for fidelity in ("planar", "wheeled"):
        for exp in PAPER:
            for seed in (0, 1):
                out.append(Case(f"{exp}-{fidelity}-seed{seed}", f"experiments/{exp}.toml", seed,
                                (f"world.fidelity={fidelity}",)))
    for exp in ("morph_ring", "push_box", "move_creature"):
        out.append(Case(f"{exp}-seed0", f"experiments/{exp}.toml"))
    out.append(Case("fig5_creature-kill2-repair-seed0", "experiments/fig5_creature.toml", 0,
                    ("faults.kill_count=2", "faults.kill_time=20", "repair.timeout=3")))
    for n, ticks in ((1000, 60), (100, 150), (300, 150)):
        out.append(Case(f"bench-{n}x{ticks}-planar", "experiments/fig5_creature.toml", 0,
                        ("world.fidelity=planar",), robots=n, ticks=ticks))
    return out


#: The fixed cases, in the order they print.
CASES = _cases()


def tick_state_bytes(trial) -> bytes:
    """The whole state of ``trial`` (a :class:`~swarm_mj.sim.Trial`) after a tick, as
    bytes: physics ``qpos`` and ``qvel``, growth, controller, floods, local stop, faults."""
    import numpy as np

    d = trial.world.data
    c = trial.controller
    parts = [np.ascontiguousarray(d.qpos).tobytes(), np.ascontiguousarray(d.qvel).tobytes(),
             trial.growth.state_bytes(), c.mode.tobytes(), c.timer.tobytes(),
             c.patience.tobytes(), trial.flags.tobytes(), trial.calls.tobytes(),
             trial.local_done.tobytes(), trial.local_stop.quiet.tobytes()]
    if trial.faults.enabled:
        parts.append(trial.faults.state_bytes())
    return b"".join(parts)


def run_case(case: Case) -> tuple[str, int, str, str]:
    """``(name, ticks, phenotype, sha256 hex)`` of one case."""
    from swarm_mj.config import load_experiment
    from swarm_mj.sim import run_trial

    h = hashlib.sha256()
    ticks = 0

    def after_tick(trial) -> None:
        nonlocal ticks
        ticks += 1
        h.update(tick_state_bytes(trial))

    if case.robots is None:
        cfg = load_experiment(case.experiment, list(case.overrides))
        metrics = run_trial(cfg, case.seed, after_tick=after_tick)
        phenotype = metrics["phenotype"]
    else:
        from swarm_mj.commands.bench import model_trial

        trial, _ = model_trial(case.robots, case.experiment, case.seed, case.overrides)
        info = None
        for _ in range(case.ticks):
            info = trial.tick()
            after_tick(trial)
        phenotype = info.phenotype
    return case.name, ticks, phenotype, h.hexdigest()


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("fingerprint", help="hash the full state of fixed cases every tick",
                       description=__doc__.splitlines()[0])
    p.add_argument("--workers", type=int, default=2,
                   help="processes to run the cases in (default 2; the hashes do not "
                        "depend on it)")
    p.add_argument("--only", default="",
                   help="run only the cases whose name contains this text")
    p.set_defaults(func=main)


def main(args: argparse.Namespace) -> int:
    from swarm_mj.errors import UserError

    cases = [c for c in CASES if args.only in c.name]
    if not cases:
        raise UserError("--only", "", repr(args.only), "text in a case name, e.g. fig5 or bench")
    if args.workers < 1:
        raise UserError("--workers", "", str(args.workers), "an integer >= 1")
    golden, why = _golden()
    same = differs = 0
    total = hashlib.sha256()
    width = max(len(c.name) for c in cases)
    if args.workers == 1:
        results = map(run_case, cases)
        pool = None
    else:
        import multiprocessing

        pool = multiprocessing.get_context("spawn").Pool(args.workers)
        results = pool.imap(run_case, cases)
    try:
        for name, ticks, phenotype, digest in results:
            line = f"{name:{width}}  {ticks:6d}  {phenotype:8s}  {digest}"
            total.update(line.encode() + b"\n")
            want = golden.get(name)
            verdict = "-" if want is None else "same" if want == (ticks, phenotype, digest) \
                else "DIFFERS"
            same += verdict == "same"
            differs += verdict == "DIFFERS"
            print(f"{line}  {verdict}", flush=True)
    finally:
        if pool is not None:
            pool.terminate()
    summary = why or f"{same} of {len(cases)} the same as the golden"
    print(f"{'all':{width}}  {len(cases):6d}  {'':8s}  {total.hexdigest()}  {summary}")
    sys.stdout.flush()
    return 1 if differs or (why and golden) else 0


def _golden() -> tuple[dict, str]:
    """The golden cases by name -> (ticks, phenotype, sha256), and why they cannot be
    compared here ("" when they can; no golden file: nothing to compare)."""
    from swarm_mj.sim.metrics import versions

    if not GOLDEN.is_file():
        return {}, "no tests/golden/fingerprint.json to compare with"
    data = json.loads(GOLDEN.read_text())
    cases = {name: (ticks, phenotype, digest) for name, ticks, phenotype, digest in
             data["cases"]}
    if platform.machine() != data["machine"]:
        return {}, f"the golden is for {data['machine']}, this machine is {platform.machine()}"
    here = versions()
    changed = [k for k in sorted(set(here) | set(data["versions"]))
               if here.get(k) != data["versions"].get(k)]
    if changed:
        return cases, (f"the golden was written with other versions ({', '.join(changed)}): "
                       "compare with care")
    return cases, ""
