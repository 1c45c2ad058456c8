"""Scene files: several objects, each a YCB name or a URDF path, with position and yaw.

Read with PyYAML (Debian's python3-yaml); every mistake is a ValueError that
names the file and the entry, raised before anything starts.
"""
import math
import os

from sake_sim.gripper import params as P
from sake_sim.model.names import WORLD_FRAME
from sake_sim.scenes import validate
from sake_sim.scenes.objects import Scene, Table, check_clearance, object_spec

_SCENE_KEYS = {"objects", "palm_clearance", "table", "target"}
_TABLE_KEYS = {"size", "position"}
_OBJECT_KEYS = {"object", "name", "position", "yaw"}
#: Names an object cannot have: the world's tf frame and the node's markers' topic (an
#: object's name is its tf frame and the last part of its pose topic; ros/node.MARKERS).
RESERVED_NAMES = {WORLD_FRAME, "markers"}


def load_scene(path, position_noise=0.0, palm_clearance=None, yaw_noise=0.0, target=None):
    """A Scene from a YAML file; every mistake is a ValueError naming it.

    Format (lengths in m, angles in rad; URDF paths relative to the file)::

        palm_clearance: 0.005          # optional, else the caller's / params' default
        target: can                    # optional: the object to grasp (else the first);
                                       #   the palm starts over it (the caller's wins)
        table:                         # optional: a fixed box on the floor; objects
          size: [0.4, 0.6, 0.2]        #   whose position is over it stand on its top
          position: [0.05, 0.0]        #   x y of its centre (optional)
        objects:
          - object: soup_can           # a YCB name or a .urdf path
            position: [0.0, 0.0]       # x y of the object's centre on the floor (optional)
            yaw: 0.3                   # turn about z (optional)
            name: can                  # optional; names must be unique
    """
    import yaml
    if not os.path.isfile(path):
        raise ValueError("scene file %s does not exist" % path)
    with open(path) as f:
        try:
            doc = yaml.safe_load(f)
        except yaml.YAMLError as e:
            raise ValueError("scene file %s is not valid YAML: %s" % (path, e)) from None

    def fail(text):
        raise ValueError("scene file %s: %s" % (path, text))
    if not isinstance(doc, dict):
        fail("expected a mapping with an 'objects' list")
    unknown = sorted(set(doc) - _SCENE_KEYS)
    if unknown:
        fail("unknown key(s) %s; valid: %s" % (", ".join(map(str, unknown)),
                                               ", ".join(sorted(_SCENE_KEYS))))
    entries = doc.get("objects")
    if not isinstance(entries, list):
        fail("'objects' must be a list")
    clearance = doc.get("palm_clearance", P.PALM_CLEARANCE if palm_clearance is None
                        else palm_clearance)
    if not isinstance(clearance, (int, float)) or isinstance(clearance, bool):
        fail("palm_clearance must be a number (m)")
    check_clearance(float(clearance))
    base = os.path.dirname(os.path.abspath(path))
    table = None
    if "table" in doc:
        t = doc["table"]
        if not isinstance(t, dict) or "size" not in t:
            fail("table must be a mapping with a 'size' [x, y, z] in m")
        unknown = sorted(set(t) - _TABLE_KEYS)
        if unknown:
            fail("table: unknown key(s) %s; valid: %s" % (", ".join(map(str, unknown)),
                                                         ", ".join(sorted(_TABLE_KEYS))))
        size, at = t["size"], t.get("position", [0.0, 0.0])
        if not _numbers(size, 3) or min(size) <= 0:
            fail("table: size must be [x, y, z], positive, in m")
        if not _numbers(at, 2):
            fail("table: position must be [x, y] in m")
        table = Table([float(v) for v in size], [float(v) for v in at])
    specs, poses = [], []
    for i, e in enumerate(entries):
        where = "objects[%d]" % i
        if not isinstance(e, dict) or "object" not in e:
            fail("%s must be a mapping with an 'object' key" % where)
        unknown = sorted(set(e) - _OBJECT_KEYS)
        if unknown:
            fail("%s: unknown key(s) %s; valid: %s" % (where, ", ".join(map(str, unknown)),
                                                        ", ".join(sorted(_OBJECT_KEYS))))
        try:
            spec = object_spec(e["object"], base)
        except ValueError as err:
            fail("%s: %s" % (where, err))
        pos = e.get("position", [0.0, 0.0])
        if not _numbers(pos, 2):
            fail("%s: position must be [x, y] in m" % where)
        yaw = e.get("yaw", 0.0)
        if not isinstance(yaw, (int, float)) or isinstance(yaw, bool) or not math.isfinite(yaw):
            fail("%s: yaw must be a number (rad)" % where)
        name = str(e.get("name", spec.name))
        if name in [s.name for s in specs]:
            if "name" in e:
                fail("%s: name %r is used twice" % (where, name))
            name = "%s_%d" % (spec.name, i)
        if name in RESERVED_NAMES:
            fail("%s: name %r is taken (the world's tf frame and the markers' topic: %s); "
                 "give the object a 'name'" % (where, name, ", ".join(sorted(RESERVED_NAMES))))
        specs.append(spec.renamed(name))
        poses.append((float(pos[0]), float(pos[1]), float(yaw)))
    target = target if target is not None else doc.get("target")
    if target is not None and target not in [s.name for s in specs]:
        fail("target %r is not one of its objects (%s)" % (
            target, ", ".join(s.name for s in specs) or "none"))
    scene = Scene(specs, position_noise, palm_clearance=float(clearance), poses=poses,
                  yaw_noise=yaw_noise, table=table, target=target)
    try:
        validate.check_scene(scene)  # where the objects stand: world, table, overlaps
    except validate.ObjectFileError as e:
        fail(str(e))
    return scene


def _numbers(values, n):
    """``values`` is a list of ``n`` finite numbers."""
    return (isinstance(values, list) and len(values) == n
            and all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
                    for v in values))
