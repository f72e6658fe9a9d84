"""May this machine compare its hashes with a golden file's? (tests only)

Hashes are the same bits on every x86-64 CPU for the same versions (swarm_mj.fpmath). So:
another architecture skips the comparison and says why; on x86-64 a version that differs
from the golden's fails in one line that names it and says how to regenerate; never a
silent pass.
"""

import platform

import pytest

from swarm_mj.sim import versions

REGENERATE = ".venv/bin/python tests/golden/regenerate.py"


def require_comparable(golden: dict, name: str) -> None:
    """Skip on another architecture than the golden's; fail if a version differs."""
    if platform.machine() != golden["machine"]:
        pytest.skip(f"{name} hashes are for {golden['machine']}; this machine is "
                    f"{platform.machine()} (MuJoCo is deterministic per architecture)")
    here = versions()
    for key in sorted(set(here) | set(golden["versions"])):
        want, got = golden["versions"].get(key), here.get(key)
        if want != got:
            pytest.fail(f"{name} was written with {key} {want}, this machine has {key} {got}: "
                        f"check the change of results, then run {REGENERATE}", pytrace=False)
