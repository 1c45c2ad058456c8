"""Checks an object description before an engine sees it.

A NaN size, an infinite or negative mass or an inertia that is not positive
definite does not make an engine refuse the file: Bullet then returns NaN poses
or drops the object through the floor, DART throws it kilometres. Each check
names the file (or object) and the field, so the mistake is found at load.
"""
import math
import xml.etree.ElementTree as ET

#: Sane bounds for a graspable object. CHOSEN: the gripper holds at most ~5 kg
#: (PAPER) and opens ~0.2 m wide (HW); anything 100x beyond is a typo, not an object.
MAX_MASS = 50.0  # kg
MAX_SIZE = 2.0  # m, any extent of a collision shape
#: Smallest extent / mass taken as real, m / kg: below it the engines' contact solvers
#: fail (CHOSEN: well below a YCB object's smallest part, mm and g).
MIN_SIZE = 1e-4
MIN_MASS = 1e-4


class ObjectFileError(ValueError):
    """An object description with an unusable value; the message names file and field."""


def _number(text, where, field):
    try:
        return float(text)
    except (TypeError, ValueError):
        raise ObjectFileError("%s: %s is %r, not a number" % (where, field, text))


def _positive(x, where, field, low, high):
    if not math.isfinite(x):
        raise ObjectFileError("%s: %s must be finite, got %r" % (where, field, x))
    if not low <= x <= high:
        raise ObjectFileError("%s: %s must be in [%g, %g], got %r" % (where, field, low, high, x))
    return x


def check_inertia(ixx, iyy, izz, ixy=0.0, ixz=0.0, iyz=0.0, where="object", field="inertia"):
    """A finite, positive-definite inertia tensor."""
    values = (ixx, iyy, izz, ixy, ixz, iyz)
    if not all(math.isfinite(v) for v in values):
        raise ObjectFileError("%s: %s must be finite, got %s" % (where, field, values))
    # Sylvester's criterion: the leading principal minors are positive.
    m1 = ixx
    m2 = ixx * iyy - ixy * ixy
    m3 = (ixx * (iyy * izz - iyz * iyz) - ixy * (ixy * izz - iyz * ixz)
          + ixz * (ixy * iyz - iyy * ixz))
    if not (m1 > 0 and m2 > 0 and m3 > 0):
        raise ObjectFileError("%s: %s is not positive definite: %s" % (where, field, values))


def check_spec(spec):
    """A primitive ObjectSpec (box, cylinder, sphere): mass and sizes; a URDF spec's file."""
    where = "object %r" % spec.name
    if spec.shape == "urdf":
        check_urdf(spec.urdf)
        return
    _positive(_number(spec.mass, where, "mass"), where, "mass", MIN_MASS, MAX_MASS)
    expected = {"box": 3, "cylinder": 2, "sphere": 1}.get(spec.shape)
    if expected is None:
        raise ObjectFileError("%s: unknown shape %r" % (where, spec.shape))
    if len(spec.size) != expected:
        raise ObjectFileError("%s: a %s needs %d sizes, got %r"
                              % (where, spec.shape, expected, spec.size))
    for i, s in enumerate(spec.size):
        _positive(_number(s, where, "size[%d]" % i), where, "size[%d]" % i, MIN_SIZE, MAX_SIZE)


def check_urdf(path):
    """Every link's inertial (mass, inertia, centre of mass) and collision geometry."""
    try:
        with open(path) as f:
            root = ET.fromstring(f.read().lstrip())  # pybullet accepts a blank first line
    except (OSError, ET.ParseError) as e:
        raise ObjectFileError("%s: cannot read the URDF: %s" % (path, e))
    links = root.findall("link")
    if not links:
        raise ObjectFileError("%s: no <link>" % path)
    for link in links:
        where = "%s, link %r" % (path, link.get("name"))
        inertial = link.find("inertial")
        if inertial is not None:
            _check_inertial(inertial, where)
        for k, col in enumerate(link.findall("collision")):
            _check_origin(col.find("origin"), "%s, collision %d" % (where, k))
            geometry = col.find("geometry")
            if geometry is not None:
                _check_geometry(geometry, "%s, collision %d" % (where, k))


def _check_inertial(inertial, where):
    mass = inertial.find("mass")
    if mass is None:
        raise ObjectFileError("%s: <inertial> without <mass>" % where)
    # (mass 0 would make a static body in pybullet only; an object must move in both)
    _positive(_number(mass.get("value"), where, "mass"), where, "mass", MIN_MASS, MAX_MASS)
    _check_origin(inertial.find("origin"), where, "centre of mass (inertial origin)")
    inertia = inertial.find("inertia")
    if inertia is None:
        raise ObjectFileError("%s: <inertial> without <inertia>" % where)
    keys = ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")
    values = [_number(inertia.get(k, "0"), where, "inertia " + k) for k in keys]
    check_inertia(*values, where=where, field="inertia")


def _check_origin(origin, where, field="origin"):
    if origin is None:
        return
    for attr in ("xyz", "rpy"):
        text = origin.get(attr)
        if text is None:
            continue
        parts = text.split()
        if len(parts) != 3:
            raise ObjectFileError("%s: %s %s needs 3 numbers, got %r" % (where, field, attr, text))
        for p in parts:
            v = _number(p, where, "%s %s" % (field, attr))
            if not math.isfinite(v) or (attr == "xyz" and abs(v) > MAX_SIZE):
                raise ObjectFileError("%s: %s %s must be finite and within %g m, got %r"
                                      % (where, field, attr, MAX_SIZE, text))


def _check_geometry(geometry, where):
    for shape in geometry:
        if shape.tag == "box":
            parts = (shape.get("size") or "").split()
            if len(parts) != 3:
                raise ObjectFileError("%s: box size needs 3 numbers, got %r"
                                      % (where, shape.get("size")))
            for p in parts:
                _positive(_number(p, where, "box size"), where, "box size", MIN_SIZE, MAX_SIZE)
        elif shape.tag in ("cylinder", "capsule"):
            for attr in ("radius", "length"):
                v = _number(shape.get(attr), where, "%s %s" % (shape.tag, attr))
                _positive(v, where, "%s %s" % (shape.tag, attr), MIN_SIZE, MAX_SIZE)
        elif shape.tag == "sphere":
            v = _number(shape.get("radius"), where, "sphere radius")
            _positive(v, where, "sphere radius", MIN_SIZE, MAX_SIZE)
        elif shape.tag == "mesh" and shape.get("scale"):
            for p in shape.get("scale").split():
                v = _number(p, where, "mesh scale")
                _positive(v, where, "mesh scale", 1e-6, 1e6)


def check_scene(scene):
    """Every object of a scene (called before the engines load it)."""
    for spec in scene.objects:
        check_spec(spec)
