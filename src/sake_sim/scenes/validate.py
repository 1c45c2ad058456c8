"""Checks an object description before an engine sees it.

A NaN size, an infinite or negative mass or an inertia that is not positive
definite does not make an engine refuse the file: Bullet then returns NaN poses
or drops the object through the floor, DART throws it kilometres. Each check
names the file (or object) and the field, so the mistake is found at load. A
scene's objects are then checked for where they stand (check_scene).
"""
import math
import xml.etree.ElementTree as ET

from sake_sim.gripper import params as P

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
        elif link.find("collision") is not None:
            # The engines would make one up (pybullet 1 kg; DART its own default).
            raise ObjectFileError("%s: a link with collision geometry has no <inertial>: give "
                                  "its mass and inertia" % where)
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
    """Every object of a scene, then where they stand (called before the engines load it):
    each within the world, wholly on the table or wholly off it, and no two overlapping.
    A scene that broke one of these started and then went wrong without a word: a can
    1 cm inside another was thrown a metre in the first half second, one at x = 1000 m
    diverged every period, one centred on the table's edge fell off at the start."""
    for spec in scene.objects:
        check_spec(spec)
    feet = [footprint(o, x, y, yaw) for o, (x, y, yaw) in zip(scene.objects, scene.poses)]
    for o, foot in zip(scene.objects, feet):
        _check_within_world(o.name, foot)
        if scene.table is not None:
            _check_support(o.name, foot, scene.table)
    for i in range(len(feet)):
        for j in range(i + 1, len(feet)):
            if feet[i].overlaps(feet[j]):
                raise ObjectFileError(
                    "objects %r and %r overlap where the scene places them (their footprints "
                    "on the floor intersect): move them apart" % (
                        scene.objects[i].name, scene.objects[j].name))


#: Overlaps shallower than this are touching, m. CHOSEN: the engines' contact slop.
OVERLAP_TOLERANCE = 0.001


class Footprint:
    """What an object covers on the floor: a circle (a cylinder or sphere standing up) or
    a turned rectangle (anything else: its collision extent's), corners in world x-y."""

    def __init__(self, centre, radius=None, corners=None):
        self.centre, self.radius, self.corners = centre, radius, corners

    def bounds(self):
        """((xmin, xmax), (ymin, ymax)) of the footprint, m."""
        if self.radius is not None:
            (x, y), r = self.centre, self.radius
            return (x - r, x + r), (y - r, y + r)
        xs, ys = zip(*self.corners)
        return (min(xs), max(xs)), (min(ys), max(ys))

    def overlaps(self, other):
        """The two intersect deeper than OVERLAP_TOLERANCE (separating axes of the
        rectangles' sides and of the line between the centres: exact for two circles or
        two rectangles; a circle just off a long rectangle's corner may be taken as
        overlapping it across a small gap: the check errs toward refusing)."""
        axes = []
        for f in (self, other):
            if f.corners is not None:
                c = f.corners
                axes += [(c[1][0] - c[0][0], c[1][1] - c[0][1]),
                         (c[2][0] - c[1][0], c[2][1] - c[1][1])]
        dx, dy = other.centre[0] - self.centre[0], other.centre[1] - self.centre[1]
        if dx or dy:
            axes.append((dx, dy))
        for ax, ay in axes:
            n = math.hypot(ax, ay)
            if n == 0.0:
                continue
            ax, ay = ax / n, ay / n
            a0, a1 = self._span(ax, ay)
            b0, b1 = other._span(ax, ay)
            if min(a1, b1) - max(a0, b0) <= OVERLAP_TOLERANCE:
                return False
        return True

    def _span(self, ax, ay):
        if self.radius is not None:
            c = self.centre[0] * ax + self.centre[1] * ay
            return c - self.radius, c + self.radius
        proj = [x * ax + y * ay for x, y in self.corners]
        return min(proj), max(proj)


def footprint(spec, x, y, yaw):
    """The footprint of ``spec`` with its extent's centre at (x, y), turned by ``yaw``."""
    if spec.shape in ("cylinder", "sphere"):
        return Footprint((x, y), radius=0.5 * spec.size[0])
    (x0, x1), (y0, y1), _ = spec.extent
    hx, hy = 0.5 * (x1 - x0), 0.5 * (y1 - y0)
    c, s = math.cos(yaw), math.sin(yaw)
    corners = [(x + c * u - s * v, y + s * u + c * v)
               for u, v in ((-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy))]
    return Footprint((x, y), corners=corners)


def _check_within_world(name, foot):
    (x0, x1), (y0, y1) = foot.bounds()
    bound = P.OBJECT_WORLD_BOUND
    if min(x0, y0) < -bound or max(x1, y1) > bound:
        raise ObjectFileError(
            "object %r stands outside the world: its footprint reaches (%.3g, %.3g) m, and an "
            "object beyond %g m of the origin on any axis is taken to have left the world"
            % (name, x1 if abs(x1) > abs(x0) else x0, y1 if abs(y1) > abs(y0) else y0, bound))


def _check_support(name, foot, table):
    """Wholly on the table's top, or wholly beside it on the floor."""
    (x0, x1), (y0, y1) = foot.bounds()
    (tx, ty), (sx, sy) = table.position, table.size[:2]
    t = (tx - 0.5 * sx, tx + 0.5 * sx), (ty - 0.5 * sy, ty + 0.5 * sy)
    inside = t[0][0] <= x0 and x1 <= t[0][1] and t[1][0] <= y0 and y1 <= t[1][1]
    apart = x1 <= t[0][0] or x0 >= t[0][1] or y1 <= t[1][0] or y0 >= t[1][1]
    if not (inside or apart):
        raise ObjectFileError(
            "object %r stands on the table's edge (its footprint %s m crosses the table top "
            "%s m): place it wholly on the table or wholly beside it" % (
                name, _fmt((x0, x1), (y0, y1)), _fmt(*t)))


def _fmt(xs, ys):
    return "x %.3f..%.3f, y %.3f..%.3f" % (xs[0], xs[1], ys[0], ys[1])
