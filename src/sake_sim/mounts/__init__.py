"""Mounts: what carries the gripper (engine-free, like the gripper's core).

A mount owns the palm's motion: its trajectories (minimum jerk), the clipping to
its travel, the stall of a blocked move and the servo of its joints. The engine
only holds and drives whatever mount joints the loaded model declares
(Backend.mount_joints, mount_positions, set_mount_velocities), so nothing above a
mount assumes how the palm moves.

* ``lift``: one prismatic axis along world z (the default, the paper's lift);
* ``gantry``: the lift under two prismatic axes along world x and y, so the palm
  can also be offset sideways;
* ``iiwa``: a KUKA LBR iiwa 14 R820 with the gripper on its flange (the seed
  paper's arm), position-controlled within KUKA's limits (sake_sim.mounts.iiwa).
"""
from sake_sim.model.iiwa import BASE_POSITION
from sake_sim.model.mounts import AXES, check_mount


def create(backend):
    """The Mount driving ``backend``'s mount joints (the one its model was built with)."""
    name = check_mount(backend.mount)
    if name == "iiwa":
        from sake_sim.mounts import iiwa
        return iiwa.IiwaMount(backend)
    from sake_sim.mounts import cartesian
    return cartesian.CartesianMount(backend, AXES[name], name)


def placement(name, scene, urdf_path):
    """Where a mount's root stands in the world (x, y, z), m, and its joints' positions
    at the start (the palm over the scene's start, its target, its face the scene's palm
    clearance above the tallest top under it): the Backend places and resets the model
    with them."""
    if check_mount(name) == "iiwa":
        from sake_sim.mounts import iiwa
        return BASE_POSITION, iiwa.home(scene, urdf_path)
    return scene.start + (scene.mount_height,), (0.0,) * len(AXES[name])
