"""The example controller plugins' multi-seed checks (``make controllers-check``).

    python scripts/controllers_check.py [--seeds 0-19] [aggregation dispersion beacon]

Measures and thresholds: :mod:`swarm_mj.plugins.checks`. Exit status 1 if any fails.
"""

import argparse
import sys

from swarm_mj.campaign.spec import parse_seeds
from swarm_mj.plugins.checks import EXPERIMENTS, check


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seeds", default="0-19")
    p.add_argument("names", nargs="*", choices=[[], *EXPERIMENTS], default=[],
                   help="which examples (default all)")
    args = p.parse_args()
    seeds = parse_seeds(args.seeds)
    ok = [check(name, seeds) for name in args.names or EXPERIMENTS]
    return 0 if all(ok) else 1


if __name__ == "__main__":
    sys.exit(main())
