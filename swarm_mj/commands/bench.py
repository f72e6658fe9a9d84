"""``swarm-mj bench``: performance figures of the simulator.

Each figure comes from one function in :data:`BENCHMARKS`, ``f(args)`` -> the lines to print
(a list, or a generator); add a function to add a figure. ``--only NAME`` runs one of them.

Scenes (physics, ir): ``N`` robots in a square arena of side ``0.2 sqrt(N)`` m (23 % of the
floor covered), each driven with its own constant random wheel speeds, so robots collide with
each other and with the walls.

Whole model (``model``): :class:`swarm_mj.sim.Trial` of an experiment (default
``experiments/fig5_creature.toml``) with ``N`` robots in a square arena that keeps the
experiment's density (fig5: 20 robots on 1.70 x 1.80 m, so 1000 robots on 12.4 x 12.4 m),
ticked ``--ticks`` times; the wall time of every tick is split by stage.
"""

from __future__ import annotations

import argparse
import math
import platform
import sys
import time

DEFAULT_EXPERIMENT = "experiments/fig5_creature.toml"


def _world(n: int, fidelity: str, seed: int = 0):
    import numpy as np

    from swarm_mj.seeding import trial_rngs
    from swarm_mj.world import World, WorldConfig

    side = max(0.2 * math.sqrt(n), 0.3)
    cfg = WorldConfig(n_robots=n, fidelity=fidelity, arena_size=(side, side))
    rngs = trial_rngs(seed)
    world = World(cfg, rngs["placement"])
    speeds = rngs["controller"].uniform(-1, 1, size=(n, 2)) * world.max_wheel_speed
    return world, np.asarray(speeds)


def bench_physics(args: argparse.Namespace) -> list[str]:
    """Bare physics: physics steps/s, control periods/s, robot-seconds per wall second."""
    lines = ["bare physics (World.step, no IR, no controller):",
             f"  {'fidelity':8} {'N':>5} {'build s':>8} {'dt s':>6} {'steps/s':>9} "
             f"{'periods/s':>9} {'robot-s/s':>10}"]
    for fidelity in args.fidelity:
        for n in args.robots:
            t0 = time.perf_counter()
            world, speeds = _world(n, fidelity)
            build = time.perf_counter() - t0
            world.step(speeds)  # warm-up
            periods = max(1, int(round(args.seconds / world.cfg.control_period)))
            t0 = time.perf_counter()
            for _ in range(periods):
                world.step(speeds)
            wall = time.perf_counter() - t0
            sim = periods * world.cfg.control_period
            steps = periods * world.cfg.substeps
            lines.append(f"  {fidelity:8} {n:5d} {build:8.2f} {world.cfg.dt:6.3f} "
                         f"{steps / wall:9.0f} {periods / wall:9.1f} {n * sim / wall:10.0f}")
    return lines


def bench_ir(args: argparse.Namespace) -> list[str]:
    """IR sensing cost per call: the culled ray cast vs MuJoCo's rangefinders."""
    import numpy as np

    lines = ["IR sensing, one call for all robots x 8 rays (ms):",
             f"  {'fidelity':8} {'N':>5} {'fast':>8} {'mujoco':>8} {'max |diff| m':>13}"]
    for fidelity in args.fidelity:
        for n in args.robots:
            world, speeds = _world(n, fidelity)
            world.step(speeds)
            reps = 5 if n >= 500 else 20

            def timed(f, reps=reps):
                f()
                t0 = time.perf_counter()
                for _ in range(reps):
                    out = f()
                return (time.perf_counter() - t0) / reps * 1e3, out

            tf, a = timed(world.ir_ranges)
            tm, b = timed(world.ir_ranges_mujoco)
            lines.append(f"  {fidelity:8} {n:5d} {tf:8.2f} {tm:8.2f} "
                         f"{float(np.max(np.abs(a - b))):13.2e}")
    return lines


def model_trial(n: int, experiment: str = DEFAULT_EXPERIMENT, seed: int = 0,
                overrides: tuple[str, ...] = ()):
    """A :class:`~swarm_mj.sim.Trial` of ``experiment`` with ``n`` robots, in a square
    arena of the experiment's robot density."""
    from swarm_mj.config import load_experiment
    from swarm_mj.sim import Trial

    base = load_experiment(experiment, list(overrides))
    w, h = base.world.arena_size
    side = math.sqrt(n * w * h / base.world.n_robots)
    cfg = load_experiment(experiment, [*overrides, f"world.n_robots={n}",
                                       f"world.arena_size=[{side:.4f}, {side:.4f}]",
                                       "world.placement_size=[]"])
    return Trial(cfg, seed), side


#: Experiment keys the model benchmark sets itself (refused in ``--set``), and from what.
BENCH_SET_KEYS = {"world.n_robots": "--robots", "world.fidelity": "--fidelity",
                  "world.arena_size": "--robots (at the experiment's density)",
                  "world.placement_size": "--robots (the whole arena)"}

#: The stages of ``Trial.tick`` (:func:`swarm_mj.sim.build.stages`), as ``bench_model``
#: prints them: (stage name, column heading); the pipeline times each itself
#: (``Trial.timings``). "other" is the rest of the tick: the loop functions' hooks.
MODEL_STAGES = (("sense", "sense"), ("neighbourhood", "nbrhood"), ("growth", "growth"),
                ("radio", "radio"), ("motion", "motion"), ("actuate", "physics"),
                ("local_stop", "lstop"))


def _time_model(trial, ticks: int) -> tuple[dict[str, float], float, list]:
    """Tick ``trial`` ``ticks`` times; ``(seconds per stage, total seconds, the wheel
    speeds of every tick's World.step)``, and the process CPU seconds of the ticks in
    ``spent["cpu"]``. The stages' seconds are the pipeline's own timings
    (``Trial.timings``) over these ticks; "other" is the rest of ``Trial.tick``."""
    import numpy as np

    before = dict(trial.timings)
    wheel_speeds: list = []
    c0, t0 = time.process_time(), time.perf_counter()
    for _ in range(ticks):
        trial.tick()
        wheel_speeds.append(np.array(trial.last_state.wheels, dtype=float))
    total = time.perf_counter() - t0
    cpu = time.process_time() - c0
    spent = {name: trial.timings[name] - before[name] for name, _ in MODEL_STAGES}
    spent["other"] = total - sum(spent.values())
    spent["cpu"] = cpu
    return spent, total, wheel_speeds


def bare_physics_seconds(world, start, wheel_speeds: list) -> float:
    """Wall seconds of the bare ``mj_step`` calls that :meth:`World.step` made for
    ``wheel_speeds`` (one ``(N, 2)`` array per tick, rad/s) from the state ``start`` (a
    copy of ``world.data`` taken before those ticks): the same model, states, controls and
    number of steps, with nothing but ``mj_step`` and a copy of the recorded controls into
    ``ctrl`` in the timed loop. The controls are recorded first by replaying the ticks'
    ``World.step`` on a copy of ``start`` (untimed)."""
    import copy

    import mujoco
    import numpy as np

    m = world.model
    calls: list[tuple[np.ndarray, int]] = []  # (ctrl, nstep) of every mj_step call
    real_step = mujoco.mj_step

    def recording_step(model, data, nstep=1):
        calls.append((data.ctrl.copy(), nstep))
        real_step(model, data, nstep)

    saved = world.data
    world.data = copy.copy(start)
    mujoco.mj_step = recording_step
    try:
        for w in wheel_speeds:
            world.step(w)
    finally:
        mujoco.mj_step = real_step
        world.data = saved
    d = copy.copy(start)
    ctrl = d.ctrl
    t0 = time.perf_counter()
    for c, nstep in calls:
        ctrl[:] = c
        real_step(m, d, nstep)
    return time.perf_counter() - t0


def measure_model(n: int, fidelity: str, experiment: str = DEFAULT_EXPERIMENT,
                  ticks: int = 50, warmup: int = 10, overrides: tuple[str, ...] = ()) -> dict:
    """The whole-model figure for ``n`` robots, as a dict (the ``--json`` object).

    Keys: ``n``, ``fidelity``, ``arena_m`` (side), ``ticks``, ``robot_s_per_s``,
    ``ms_per_tick``, ``cpu_ms_per_tick`` (process CPU time: steadier than wall time on a
    shared machine), ``stages`` (ms per tick by stage, :data:`MODEL_STAGES` + "other"),
    ``physics_ms_per_tick`` (the bare ``mj_step`` loop), ``physics_ratio`` (the whole model's
    wall time over that of the bare loop, same model, same number of steps, same run),
    ``peak_rss_mb`` (``ru_maxrss`` of the process so far), ``build_s`` (Trial construction,
    all of it), ``compile_s`` (``spec.compile()``, or ``fast_compile.compile_planar`` with
    its specs for big planar scenes; part of ``build_s``), ``links``."""
    import resource

    t0 = time.perf_counter()
    trial, side = model_trial(n, experiment,
                              overrides=(*overrides, f"world.fidelity={fidelity}"))
    build = time.perf_counter() - t0
    for _ in range(warmup):
        trial.tick()
    import copy

    world = trial.world
    start = copy.copy(world.data)
    spent, total, wheel_speeds = _time_model(trial, ticks)
    bare = bare_physics_seconds(world, start, wheel_speeds)
    sim = ticks * world.cfg.control_period
    names = [name for name, _ in MODEL_STAGES] + ["other"]
    return {
        "n": n, "fidelity": fidelity, "arena_m": round(side, 4), "ticks": ticks,
        "robot_s_per_s": n * sim / total,
        "ms_per_tick": total / ticks * 1e3,
        "cpu_ms_per_tick": spent["cpu"] / ticks * 1e3,
        "stages": {k: spent[k] / ticks * 1e3 for k in names},
        "physics_ms_per_tick": bare / ticks * 1e3,
        "physics_ratio": total / bare,
        "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
        "build_s": build,
        "compile_s": world.build_seconds["compile"],
        "links": len(trial.growth.links()),
    }


def bench_model(args: argparse.Namespace):
    """The whole model (Trial.tick): ms per tick by stage, robot-seconds per wall second;
    with ``--json``, one JSON object per figure (:func:`measure_model`) instead. Yields the
    lines as each figure is measured."""
    import json

    names = [name for name, _ in MODEL_STAGES] + ["other"]
    heads = [head for _, head in MODEL_STAGES] + ["other"]
    if not args.json:
        yield (f"whole model (Trial.tick of {args.experiment}, {args.ticks} ticks after "
               f"{args.warmup} warm-up; ms per tick by stage; cpu = process CPU ms per tick; "
               "ratio = total / bare mj_step loop):")
        yield ("  " + f"{'fidelity':8} {'N':>6} {'arena m':>7} {'build s':>7} {'comp s':>6} "
               + " ".join(f"{h:>7}" for h in heads) + f" {'total':>7} {'cpu':>7} {'robot-s/s':>9} "
               f"{'ratio':>5} {'links':>5} {'maxrss MB':>9}")
    for fidelity in args.fidelity:
        for n in args.robots:
            r = measure_model(n, fidelity, args.experiment, args.ticks, args.warmup,
                              tuple(args.set))
            if args.json:
                yield json.dumps(r)
                continue
            yield ("  " + f"{fidelity:8} {n:6d} {r['arena_m']:7.2f} {r['build_s']:7.2f} "
                   f"{r['compile_s']:6.2f} " + " ".join(f"{r['stages'][k]:7.2f}" for k in names)
                   + f" {r['ms_per_tick']:7.2f} {r['cpu_ms_per_tick']:7.2f} "
                   f"{r['robot_s_per_s']:9.0f} "
                   f"{r['physics_ratio']:5.2f} {r['links']:5d} {r['peak_rss_mb']:9.0f}")


def bench_envs(args: argparse.Namespace) -> list[str]:
    """Learning environments (:mod:`swarm_mj.envs`): PettingZoo ParallelEnv steps per
    second (one step = one control period of every robot, random wheel speeds), on the
    aggregation task at 20 and 100 robots (the arena keeps the 20-robot density)."""
    import numpy as np

    try:
        from swarm_mj.envs import parallel_env
    except ImportError:
        return ["learning environments: not installed (pip install -e '.[envs]')"]
    lines = ["learning environments (PettingZoo ParallelEnv, aggregation task, planar):",
             f"  {'N':>5} {'reset s':>8} {'env steps/s':>12} {'robot-steps/s':>14}"]
    for n in (20, 100):
        side = 3.0 * math.sqrt(n / 20)
        t0 = time.perf_counter()
        env = parallel_env(None, "aggregation", world__n_robots=n,
                           world__arena_size=[side, side],
                           world__placement_size=[side - 0.4, side - 0.4],
                           stop__max_time=1e6)
        env.reset(seed=0)
        reset = time.perf_counter() - t0
        rng = np.random.default_rng(0)
        steps = 100
        actions = [{a: rng.uniform(-5, 5, 2).astype(np.float32) for a in env.agents}
                   for _ in range(steps)]
        env.step(actions[0])  # warm-up
        t0 = time.perf_counter()
        for act in actions:
            env.step(act)
        wall = time.perf_counter() - t0
        lines.append(f"  {n:5d} {reset:8.2f} {steps / wall:12.1f} {n * steps / wall:14.0f}")
    return lines


#: The benchmarks, in the order they print: (name, function).
BENCHMARKS = [("physics", bench_physics), ("ir", bench_ir), ("model", bench_model),
              ("envs", bench_envs)]


def _int_list(text: str) -> list[int]:
    from swarm_mj.errors import UserError

    try:
        out = [int(v) for v in text.split(",")]
    except ValueError:
        raise UserError("--robots", "", repr(text), "comma-separated integers, e.g. 100,1000") \
            from None
    if any(v < 1 for v in out):
        raise UserError("--robots", "", repr(text), "robot counts >= 1")
    return out


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("bench", help="print performance figures",
                       description=__doc__.splitlines()[0])
    p.add_argument("--robots", default="100,1000",
                   help="comma-separated robot counts (default 100,1000)")
    p.add_argument("--fidelity", choices=("planar", "wheeled", "both"), default="both",
                   help="robot model (default both)")
    p.add_argument("--seconds", type=float, default=2.0,
                   help="simulated seconds per physics figure (default 2)")
    p.add_argument("--only", choices=[name for name, _ in BENCHMARKS],
                   help="run one benchmark only")
    p.add_argument("--experiment", default=DEFAULT_EXPERIMENT,
                   help=f"experiment of the model benchmark (default {DEFAULT_EXPERIMENT})")
    p.add_argument("--ticks", type=int, default=50,
                   help="timed ticks per model figure (default 50)")
    p.add_argument("--warmup", type=int, default=10,
                   help="untimed ticks before them (default 10)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="model benchmark: override an experiment key (repeatable)")
    p.add_argument("--json", action="store_true",
                   help="with --only model: one JSON object per figure on stdout")
    p.set_defaults(func=main)


def main(args: argparse.Namespace) -> int:
    import mujoco

    from swarm_mj.errors import UserError

    if not args.seconds > 0:
        raise UserError("--seconds", "", repr(args.seconds), "a number > 0")
    if args.ticks < 1 or args.warmup < 0:
        raise UserError("--ticks/--warmup", "", f"{args.ticks}/{args.warmup}",
                        "ticks >= 1, warm-up >= 0")
    if args.json and args.only != "model":
        raise UserError("--json", "", "without --only model", "--only model --json")
    for item in args.set:  # the bench sets these itself, from --robots and --fidelity
        key = item.split("=", 1)[0].strip()
        if key in BENCH_SET_KEYS:
            raise UserError("--set", "", repr(item), f"a key other than {key}, which the "
                            f"bench sets from {BENCH_SET_KEYS[key]}")
    args.robots = _int_list(args.robots) if isinstance(args.robots, str) else args.robots
    if isinstance(args.fidelity, str):
        args.fidelity = ["planar", "wheeled"] if args.fidelity == "both" else [args.fidelity]
    print(f"swarm-mj bench: mujoco {mujoco.__version__}, {platform.machine()}, "
          f"python {platform.python_version()}", file=sys.stderr if args.json else sys.stdout)
    for name, func in BENCHMARKS:
        if args.only and name != args.only:
            continue
        for line in func(args):
            print(line, flush=True)
    return 0
