"""The extent of a URDF object's collision geometry, parsed without an engine.

One engine-free computation serves both engines: the scene stands an object
on the floor by it and hangs the palm above its real top.
"""
import functools
import math
import os
import xml.etree.ElementTree as ET

import numpy as np


def _rpy_matrix(r, p, y):
    cr, sr, cp, sp, cy, sy = (math.cos(r), math.sin(r), math.cos(p), math.sin(p),
                              math.cos(y), math.sin(y))
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def _origin(element):
    T = np.eye(4)
    o = element.find("origin") if element is not None else None
    if o is not None:
        T[:3, :3] = _rpy_matrix(*[float(v) for v in o.get("rpy", "0 0 0").split()])
        T[:3, 3] = [float(v) for v in o.get("xyz", "0 0 0").split()]
    return T


def _geometry_points(geom, base_dir, path):
    """Points whose hull is the geometry (local frame), for its extent."""
    box, cyl, sph, mesh = (geom.find(k) for k in ("box", "cylinder", "sphere", "mesh"))
    if box is not None:
        h = 0.5 * np.array([float(v) for v in box.get("size").split()])
        return np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * h
    if cyl is not None:
        r, h = float(cyl.get("radius")), float(cyl.get("length"))
        a = np.linspace(0.0, 2 * math.pi, 73)
        rim = np.stack([r * np.cos(a), r * np.sin(a)], 1)
        return np.vstack([np.hstack([rim, np.full((len(a), 1), z)]) for z in (-0.5 * h, 0.5 * h)])
    if sph is not None:
        r = float(sph.get("radius"))
        return np.array([[sx, sy, sz] for sx in (-r, r) for sy in (-r, r) for sz in (-r, r)])
    if mesh is not None:
        loaded, scale = _load_mesh(mesh, base_dir, path)
        return np.asarray(loaded.vertices) * scale
    raise ValueError("%s: a collision without box, cylinder, sphere or mesh" % path)


def _load_mesh(mesh, base_dir, path):
    """A collision's <mesh> loaded (trimesh) and its scale, per axis."""
    import trimesh
    scale = np.array([float(v) for v in mesh.get("scale", "1 1 1").split()])
    return trimesh.load(_mesh_file(mesh, base_dir, path), force="mesh"), scale


def _mesh_file(mesh, base_dir, path):
    name = mesh.get("filename", "")
    if name.startswith("file://"):
        name = name[len("file://"):]
    if name.startswith("package://"):
        raise ValueError("%s: package:// meshes are not supported in object files; use a "
                         "path relative to the URDF" % path)
    file = name if os.path.isabs(name) else os.path.join(base_dir, name)
    if not os.path.isfile(file):
        raise ValueError("%s: collision mesh %s does not exist" % (path, file))
    return file


def _collisions(path):
    """(geometry element, its 4x4 pose in the root link's frame, the URDF's folder) of
    every collision of the links reached from the root by fixed joints (movable ones
    at their zero)."""
    try:
        root = ET.parse(path).getroot()
    except (ET.ParseError, OSError) as e:
        raise ValueError("cannot read URDF %s: %s" % (path, e)) from None
    links = {l.get("name"): l for l in root.findall("link")}
    children = {}
    for j in root.findall("joint"):
        parent, child = j.find("parent"), j.find("child")
        if parent is not None and child is not None:
            children.setdefault(parent.get("link"), []).append((child.get("link"), _origin(j)))
    child_names = {c for cs in children.values() for c, _ in cs}
    roots = [n for n in links if n not in child_names]
    if len(roots) != 1:
        raise ValueError("URDF %s: expected one root link, found %d" % (path, len(roots)))
    base_dir = os.path.dirname(os.path.abspath(path))
    out = []
    stack = [(roots[0], np.eye(4))]
    while stack:
        name, T = stack.pop()
        for col in links[name].findall("collision") if name in links else ():
            geom = col.find("geometry")
            if geom is not None:
                out.append((geom, T @ _origin(col), base_dir))
        stack.extend((c, T @ o) for c, o in children.get(name, ()))
    return out


@functools.lru_cache(maxsize=None)
def urdf_extent(path):
    """Axis-aligned extent of a URDF object's collision geometry in its root link's
    frame, ((xmin, xmax), (ymin, ymax), (zmin, zmax)), m: every link reached from the
    root by fixed joints (movable ones at their zero). Engine-free: parsed here."""
    points = []
    for geom, M, base_dir in _collisions(path):
        local = _geometry_points(geom, base_dir, path)
        points.append(local @ M[:3, :3].T + M[:3, 3])
    if not points:
        raise ValueError("URDF %s has no collision geometry" % path)
    pts = np.vstack(points)
    lo, hi = pts.min(0), pts.max(0)
    return tuple((float(a), float(b)) for a, b in zip(lo, hi))


@functools.lru_cache(maxsize=None)
def mesh_triangles(path):
    """The triangles of a URDF object's mesh collisions in its root link's frame, an
    (n, 3, 3) array, m (n = 0 without meshes): what a ray cast that misses meshes
    (DART's) tests the proximity rays against. Links as urdf_extent."""
    out = []
    for geom, M, base_dir in _collisions(path):
        mesh = geom.find("mesh")
        if mesh is None:
            continue
        loaded, scale = _load_mesh(mesh, base_dir, path)
        tri = np.asarray(loaded.triangles) * scale
        out.append(tri @ M[:3, :3].T + M[:3, 3])
    return np.concatenate(out) if out else np.zeros((0, 3, 3))
