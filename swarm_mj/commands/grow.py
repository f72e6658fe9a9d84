"""``swarm-mj grow``: grow a genome's structure on a static graph, without physics.

Agents sit still on a graph: ``complete`` (everyone connected) or ``delaunay`` (positions
drawn uniformly, from the trial's "placement" stream, in a square of side
``cutoff * sqrt(N / 4)``, i.e. 4 agents per cutoff^2 on average, which keeps the pruned
Delaunay graph mostly connected: mean degree ~5.5). Agent 0 is the seed. The run stops when
the structure matches the genome's target, when nothing more can happen (quiescent), or
after ``--max-steps``.
"""

from __future__ import annotations

import argparse
import json
import math
import re
import sys

from swarm_mj.errors import UserError

DEFAULT_CUTOFF = 1.0
DEFAULT_MAX_STEPS = 5000
_PARAM_RE = re.compile(r"^\s*([A-Za-z][A-Za-z0-9_]*)\s*=\s*(-?\d+)\s*$")


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "grow", help="grow a genome's structure on a static graph (no physics)",
        description=__doc__.splitlines()[0], epilog=__doc__.split("\n\n", 1)[1])
    p.add_argument("--genome", required=True,
                   help="a preset (chain, creature) or a path to a genome .toml file")
    p.add_argument("--param", action="append", default=[], metavar="NAME=INT",
                   help="override a genome parameter (repeatable), e.g. --param xN=7")
    p.add_argument("--agents", required=True, metavar="N", help="number of agents (>= 1)")
    p.add_argument("--graph", default="delaunay", metavar="delaunay|complete",
                   help="neighbourhood: pruned Delaunay of random positions in a square of side "
                   "cutoff*sqrt(N/4) (default), or complete")
    p.add_argument("--cutoff", default=str(DEFAULT_CUTOFF), metavar="D",
                   help=f"Delaunay edge cutoff D (default {DEFAULT_CUTOFF})")
    p.add_argument("--seed", default="0", metavar="S", help="trial seed (default 0)")
    p.add_argument("--loss", default="0", metavar="P",
                   help="message loss probability in [0, 1) (default 0)")
    p.add_argument("--latency", default="0", metavar="LO[:HI]",
                   help="extra message latency in steps, fixed or uniform LO..HI (default 0)")
    p.add_argument("--duplicate", default="0", metavar="P",
                   help="message duplication probability in [0, 1] (default 0)")
    p.add_argument("--max-steps", default=str(DEFAULT_MAX_STEPS), metavar="K",
                   help=f"step limit (default {DEFAULT_MAX_STEPS})")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def _int(text: str, name: str, lo: int) -> int:
    try:
        v = int(text)
    except ValueError:
        raise UserError(name, "", repr(text), f"an integer >= {lo}") from None
    if v < lo:
        raise UserError(name, "", repr(text), f"an integer >= {lo}")
    return v


def _float(text: str, name: str, lo: float, hi: float, hi_open: bool = False) -> float:
    try:
        v = float(text)
    except ValueError:
        v = math.nan
    bad = not (lo <= v <= hi) or (hi_open and v >= hi)
    if bad or not math.isfinite(v):
        rng = f"[{lo}, {hi})" if hi_open else f"[{lo}, {hi}]"
        raise UserError(name, "", repr(text), f"a number in {rng}")
    return v


def parse_params(items: list[str]) -> dict[str, int]:
    """``["xN=7", "yN=3"]`` -> ``{"xN": 7, "yN": 3}``; a bad item is a :class:`UserError`."""
    out: dict[str, int] = {}
    for item in items:
        m = _PARAM_RE.match(item)
        if not m:
            raise UserError("--param", "", repr(item), "NAME=INTEGER, e.g. xN=7")
        out[m.group(1)] = int(m.group(2))
    return out


def _latency(text: str):
    parts = text.split(":")
    if len(parts) == 1:
        return _int(parts[0], "--latency", 0)
    if len(parts) == 2:
        lo, hi = (_int(x, "--latency", 0) for x in parts)
        if hi < lo:
            raise UserError("--latency", "", repr(text), "LO:HI with LO <= HI")
        return (lo, hi)
    raise UserError("--latency", "", repr(text), "LO or LO:HI (integers >= 0)")


def run(args: argparse.Namespace) -> int:
    import numpy as np

    from swarm_mj.growth import (
        Growth,
        Medium,
        classify,
        complete_graph,
        load_genome,
        pruned_delaunay,
        target_structure,
    )
    from swarm_mj.seeding import check_seed, trial_rngs

    n = _int(args.agents, "--agents", 1)
    if args.graph not in ("delaunay", "complete"):
        raise UserError("--graph", "", repr(args.graph), "delaunay or complete")
    cutoff = _float(args.cutoff, "--cutoff", 0.0, math.inf)
    if cutoff <= 0:
        raise UserError("--cutoff", "", repr(args.cutoff), "a number > 0")
    seed = check_seed(_int(args.seed, "--seed", 0))
    loss = _float(args.loss, "--loss", 0.0, 1.0, hi_open=True)
    duplicate = _float(args.duplicate, "--duplicate", 0.0, 1.0)
    latency = _latency(args.latency)
    max_steps = _int(args.max_steps, "--max-steps", 1)
    genome = load_genome(args.genome, parse_params(args.param))
    target = target_structure(genome)

    rngs = trial_rngs(seed)
    if args.graph == "complete":
        graph = complete_graph(n)
    else:
        side = cutoff * math.sqrt(n / 4.0)
        graph = pruned_delaunay(rngs["placement"].uniform(0.0, side, size=(n, 2)), cutoff)
    medium = Medium(rngs["medium"], loss=loss, latency=latency, duplicate=duplicate)
    growth = Growth(genome, n, medium, seed_agent=0)

    steps, phenotype, complete = 0, "partial", False
    while steps < max_steps:
        growth.step(graph)
        steps += 1
        phenotype = classify(genome, growth.links(), growth.grad, 0, target=target)
        if phenotype == "match":
            complete = True
            break
        if growth.quiescent(graph):
            break
    links = growth.links()
    names = genome.port_names
    if args.json:
        out = {
            "agents": n,
            "steps": steps,
            "complete": complete,
            "phenotype": phenotype,
            "links": [{"parent": int(p), "child": int(c), "port": names[int(k)]}
                      for p, c, k in links],
            "gradients": {name: growth.grad[:, k].astype(np.int64).tolist()
                          for k, name in enumerate(names)},
        }
        return _emit(json.dumps(out, separators=(",", ":")) + "\n")
    in_struct = int(growth.in_structure().sum())
    status = "complete" if complete else ("quiescent" if steps < max_steps else "step limit")
    lines = [f"genome {genome.name} {genome.params} on {args.graph} graph of {n} agents, "
             f"seed {seed}",
             f"{status} after {steps} steps: phenotype {phenotype}, {len(links)} links, "
             f"{in_struct}/{len(target)} agents of the target in the structure",
             f"messages: {medium.messages_sent} sent, {medium.messages_dropped} dropped"]
    lines += [f"  {names[int(k)]} {int(c)}<-{int(p)}" for p, c, k in links]
    return _emit("\n".join(lines) + "\n")


def _emit(text: str) -> int:
    """Write ``text`` to stdout; a closed pipe (``| head``) is not an error."""
    try:
        sys.stdout.write(text)
        sys.stdout.flush()
    except BrokenPipeError:
        import os

        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    return 0
