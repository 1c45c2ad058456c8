"""The engine settings a comparison can run, by name.

Each is the keyword arguments of :func:`sake_sim.orchestration.trial.run_trial`.
"""
VARIANTS = {
    "bullet": dict(engine="bullet"),
    "dart": dict(engine="dart"),  # DART with Bullet's collision detector (the default)
    "mujoco": dict(engine="mujoco"),
    "dart-ode": dict(engine="dart", collision_detector="ode"),
    "dart-fcl": dict(engine="dart", collision_detector="fcl"),
    "dart-dart": dict(engine="dart", collision_detector="dart"),
    # pybullet's default solver, sequential impulses, instead of the exact MLCP one (Dantzig)
    "bullet-si": dict(engine="bullet", solver="si"),
    "bullet-si-iters1000": dict(engine="bullet", solver="si", solver_iterations=1000),
    "bullet-2ms": dict(engine="bullet", timestep=0.002),
    "dart-2ms": dict(engine="dart", timestep=0.002),
    "mujoco-2ms": dict(engine="mujoco", timestep=0.002),
    "bullet-literal": dict(engine="bullet", servo_form="literal"),
    "dart-literal": dict(engine="dart", servo_form="literal"),
    "mujoco-literal": dict(engine="mujoco", servo_form="literal"),
    # the paper's underactuation against a plain position-controlled coupled gripper
    "bullet-coupled": dict(engine="bullet", actuation="coupled"),
    "dart-coupled": dict(engine="dart", actuation="coupled"),
    "mujoco-coupled": dict(engine="mujoco", actuation="coupled"),
    # gripper models (model.geometry.MODELS): one box per link (the default); SAKE's
    # meshes with convex collision pieces (DART: ODE's detector); the raw meshes
    "bullet-boxes": dict(engine="bullet", model="boxes"),
    "dart-boxes": dict(engine="dart", model="boxes"),
    "bullet-mesh": dict(engine="bullet", model="mesh"),
    "dart-mesh": dict(engine="dart", model="mesh"),
    "bullet-raw-mesh": dict(engine="bullet", model="raw-mesh"),
    "dart-raw-mesh": dict(engine="dart", model="raw-mesh"),
    "mujoco-boxes": dict(engine="mujoco", model="boxes"),
    "mujoco-mesh": dict(engine="mujoco", model="mesh"),
    # mounts (sake_sim.model.mounts.MOUNTS): the lift under an x-y gantry (the same grasp)
    "bullet-gantry": dict(engine="bullet", mount="gantry"),
    "dart-gantry": dict(engine="dart", mount="gantry"),
    "mujoco-gantry": dict(engine="mujoco", mount="gantry"),
}

DEFAULT_VARIANTS = ("bullet", "dart", "mujoco", "dart-ode", "bullet-coupled", "dart-coupled",
                    "mujoco-coupled")
DEFAULT_OBJECTS = ("soup_can", "coffee_can", "cracker_box", "tennis_ball", "baseball")


def resolve(names):
    unknown = [n for n in names if n not in VARIANTS]
    if unknown:
        raise ValueError("unknown variant(s) %s; choose from: %s"
                         % (", ".join(unknown), ", ".join(VARIANTS)))
    return [(n, VARIANTS[n]) for n in names]
