"""Draw the morphology presets: docs/images/morph_static.png and morph_mobile.png.

Static (default): each panel shows agents on a pruned Delaunay graph (connections grey),
the links grown with 30 % message loss (coloured by port type, as in the videos), the seed
circled. Where the shape does not fit the random placement (a loop whose ends are not
neighbours), the panel shows the growth on a complete graph instead, drawn with a
force-directed layout of its links.

Mobile (``--mobile``): the final state of each ``experiments/morph_<preset>.toml`` run,
seed 0 (planar): robots (green: in the structure), connections grey, links by port type.

    .venv/bin/python scripts/draw_morphologies.py [--mobile]
"""

import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import networkx as nx  # noqa: E402
import numpy as np  # noqa: E402

from swarm_mj.config import load_experiment  # noqa: E402
from swarm_mj.growth import (  # noqa: E402
    Growth,
    Medium,
    classify,
    complete_graph,
    load_genome,
    pruned_delaunay,
    target_structure,
)
from swarm_mj.observe.colors import PORT_RGB  # noqa: E402
from swarm_mj.seeding import trial_rngs  # noqa: E402
from swarm_mj.sim import run_trial  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]

PRESETS = [("ring", {"xN": 6}), ("star", {"xN": 3}), ("binary_tree", {"d": 2}),
           ("ladder", {"xN": 4}), ("footed_creature", {"xN": 5, "yN": 3}),
           ("comb", {"xN": 4, "yN": 3})]
N, LOSS = 40, 0.3


def grow(genome, graph, seed):
    target = target_structure(genome)
    gr = Growth(genome, graph.n, Medium(trial_rngs(seed)["medium"], loss=LOSS))
    for _ in range(3000):
        gr.step(graph)
        if classify(genome, gr.links(), gr.grad, 0, target=target) == "match":
            return gr
        if gr.quiescent(graph):
            return None
    return None


def main():
    fig, axes = plt.subplots(2, 3, figsize=(9, 6.2))
    for ax, (name, params) in zip(axes.ravel(), PRESETS, strict=True):
        genome = load_genome(name, params)
        found = None
        for seed in range(40):
            pts = trial_rngs(seed)["placement"].uniform(0.0, math.sqrt(N / 4.0), (N, 2))
            graph = pruned_delaunay(pts, 1.0)
            gr = grow(genome, graph, seed)
            if gr is not None:
                found = (pts, graph, gr, f"pruned Delaunay, seed {seed}")
                break
        if found is None:
            gr = grow(genome, complete_graph(N), 0)
            links = gr.links()
            g = nx.Graph([(int(a), int(b)) for a, b, _ in links])
            lay = nx.kamada_kawai_layout(g)
            pts = np.zeros((N, 2))
            for k, xy in lay.items():
                pts[k] = xy
            found = (pts, None, gr, "complete graph, force layout")
        pts, graph, gr, where = found
        links = gr.links()
        members = sorted({0} | {int(a) for a in links[:, :2].ravel()})
        if graph is not None:
            for a, b in graph.edges:
                ax.plot(*pts[[a, b]].T, color="0.85", lw=0.6, zorder=1)
            ax.scatter(*pts.T, s=10, color="0.6", zorder=2)
        for a, b, p in links.tolist():
            ax.plot(*pts[[a, b]].T, color=PORT_RGB[p % len(PORT_RGB)] / 255, lw=2.5, zorder=3)
        ax.scatter(*pts[members].T, s=28, color="tab:green", zorder=4)
        ax.scatter(*pts[0], s=120, facecolors="none", edgecolors="k", lw=1.5, zorder=5)
        ports = ", ".join(genome.port_names)
        ax.set_title(f"{name} {params}\n{len(members)} agents, ports {ports}\n{where}",
                     fontsize=8)
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])
    fig.tight_layout()
    out = ROOT / "docs" / "images" / "morph_static.png"
    fig.savefig(out, dpi=80)
    print(out)


class LastFrame:
    """A sink that keeps the run's last frame (and its scene)."""

    last_frame_only = True

    def start(self, scene):
        self.scene = scene

    def record(self, frame):
        self.frame = frame

    def close(self, summary):
        pass


def mobile(seed: int = 0):
    fig, axes = plt.subplots(2, 3, figsize=(9, 6.4))
    for ax, (name, _) in zip(axes.ravel(), PRESETS, strict=True):
        cfg = load_experiment(ROOT / "experiments" / f"morph_{name}.toml")
        sink = LastFrame()
        m = run_trial(cfg, seed, observers=[sink])
        f, r = sink.frame, sink.scene.robot_radius
        xy = f.poses[:, :2]
        members = sorted({0} | {int(a) for a in f.links[:, :2].ravel()})
        for a, b in f.connections:
            ax.plot(*xy[[a, b]].T, color="0.85", lw=0.6, zorder=1)
        for a, b, p in f.links.tolist():
            ax.plot(*xy[[a, b]].T, color=PORT_RGB[p % len(PORT_RGB)] / 255, lw=2.5, zorder=3)
        for k in range(len(xy)):
            ax.add_patch(plt.Circle(xy[k], r, color="tab:green" if k in members else "0.6",
                                    alpha=0.6, zorder=2))
        w, h = cfg.world.arena_size
        ax.add_patch(plt.Rectangle((-w / 2, -h / 2), w, h, fill=False, lw=0.8))
        t = m["t_complete_s"]
        done = f"complete at {t:.1f} s" if t is not None else "not complete"
        ax.set_title(f"{cfg.name}, seed {seed}: {m['phenotype']}\n{cfg.world.n_robots} "
                     f"robots, {done}", fontsize=8)
        ax.set_xlim(-w / 2 - 0.02, w / 2 + 0.02)
        ax.set_ylim(-h / 2 - 0.02, h / 2 + 0.02)
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])
        for spine in ax.spines.values():  # the arena's walls are the frame
            spine.set_visible(False)
    fig.tight_layout()
    out = ROOT / "docs" / "images" / "morph_mobile.png"
    fig.savefig(out, dpi=80)
    print(out)


if __name__ == "__main__":
    mobile() if "--mobile" in sys.argv[1:] else main()
