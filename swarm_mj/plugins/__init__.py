"""Controller plugins: user-written controllers that replace the built-in motion.

    spec         the ``[controller]`` section: the class's dotted path, its Params
    base         what a plugin gets (its view, its robot's spec, its generator) and returns
    aggregation  example: robots gather into one cluster
    dispersion   example: robots spread over the arena
    beacon       example: a leader's beacon flooded over the radio, the flock follows it

A plugin is a class with ``step(view) -> (wheels, messages)``; docs/controllers.md says
how to write one. The interface (``spec``, ``base``) and the examples import nothing of
the simulator (its plugin stage, :mod:`swarm_mj.sim.plugin_stage`, calls them);
``checks`` runs trials.
"""
