"""The scene a name on the command line stands for: a YCB object, ``empty``, a URDF
object or a scene file. It sits above both the object catalogue (scenes.objects) and
the scene files (scenes.scene_file), which builds on the catalogue.
"""
from sake_sim.gripper import params as P
from sake_sim.scenes.objects import Scene, check_clearance, object_spec
from sake_sim.scenes.scene_file import load_scene


def scene_for(name, position_noise=0.0, palm_clearance=P.PALM_CLEARANCE, yaw_noise=0.0,
              target=None):
    """The scene named on the command line: a YCB object, ``empty``, a URDF path, or a
    scene file (``.yaml``/``.yml``, see load_scene). ``target``: the object to grasp, by
    name (a scene file's own ``target``, else its first object)."""
    check_clearance(palm_clearance)
    if name in (None, "", "empty", "none"):
        return Scene([], position_noise, target=target)
    if isinstance(name, str) and name.endswith((".yaml", ".yml")):
        return load_scene(name, position_noise, palm_clearance, yaw_noise, target)
    return Scene([object_spec(name)], position_noise, palm_clearance=palm_clearance,
                 yaw_noise=yaw_noise, target=target)
