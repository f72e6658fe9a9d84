"""The ``swarm-mj`` sub-commands, one module each (see :mod:`swarm_mj.cli`)."""
