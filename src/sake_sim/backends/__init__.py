"""Physics backends behind one interface (:mod:`sake_sim.backends.base`).

Engines are imported lazily so that using one never needs the other installed.
"""
ENGINES = ("bullet", "dart", "mujoco")


def create(engine, gui=False, timestep=None, **options):
    """Returns an unloaded Backend for ``engine`` (one of ENGINES)."""
    kwargs = dict(options)
    if timestep is not None:
        kwargs["timestep"] = timestep
    if engine == "bullet":
        from sake_sim.backends.bullet import BulletBackend
        return BulletBackend(gui=gui, **kwargs)
    if engine == "dart":
        from sake_sim.backends.dart import DartBackend
        if gui:
            raise ValueError("the dart backend has no GUI; use engine 'bullet' for gui:=true")
        return DartBackend(**kwargs)
    if engine == "mujoco":
        from sake_sim.backends.mujoco import MujocoBackend
        return MujocoBackend(gui=gui, **kwargs)
    raise ValueError("unknown engine %r; choose one of: %s" % (engine, ", ".join(ENGINES)))
