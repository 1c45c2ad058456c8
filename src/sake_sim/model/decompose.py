"""Convex collision pieces of SAKE's Gen2 meshes, by CoACD (reproducible).

    python -m sake_sim.model.decompose            # regenerate urdf/meshes/collision/
    python -m sake_sim.model.decompose --check    # exit 1 if the pieces are stale

The meshes are non-convex (the seed paper's first problem: non-convex meshes
push objects away and make fingers jump), and a moving body in Bullet can only
be a set of convex shapes. CoACD (collision-aware approximate convex
decomposition, pinned in requirements.txt) cuts each link's mesh into convex
hulls; trimesh reads the STL and writes one OBJ per hull. The run takes about
two minutes (mostly the palm's 20k triangles), so the staleness test does not
re-run it: ``pieces.json`` records the SHA-256 of every input mesh, the
settings and the library versions that made the pieces, and of every piece,
and ``--check`` (the test) compares them with the current ones.
"""
import argparse
import hashlib
import json
import os
import sys

MESH_DIR = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", "..", "urdf",
                                        "meshes"))
VISUAL_DIR = os.path.join(MESH_DIR, "ezgripper_gen2")
COLLISION_DIR = os.path.join(MESH_DIR, "collision")
MANIFEST = os.path.join(COLLISION_DIR, "pieces.json")

#: SAKE's three Gen2 meshes (HW: SAKErobotics/EZGripper ezgripper_driver/meshes/ezgripper_gen2).
PALM_MESH = "SAKE_Palm_Dual_Gen2.stl"
BASE_MESH = "SAKE_Finger_L1_Gen2.stl"
TIP_MESH = "SAKE_Finger_L2_Gen2.stl"
MESHES = (PALM_MESH, BASE_MESH, TIP_MESH)

#: CoACD settings per mesh. CHOSEN by measurement (urdf/README.md, "Collision pieces"):
#: concavity threshold 0.05 (CoACD's default), at most ``max_convex_hull`` hulls of at
#: most ``max_ch_vertex`` vertices each (Bullet's convex-convex cost grows with the
#: vertices), seed 0 so a re-run gives the same pieces.
SETTINGS = {
    PALM_MESH: dict(threshold=0.05, max_convex_hull=8, max_ch_vertex=48, decimate=True, seed=0),
    BASE_MESH: dict(threshold=0.05, max_convex_hull=8, max_ch_vertex=48, decimate=True, seed=0),
    TIP_MESH: dict(threshold=0.05, max_convex_hull=8, max_ch_vertex=48, decimate=True, seed=0),
}


def _sha(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def piece_name(mesh, i):
    return "%s_%02d.obj" % (mesh[:-4], i)


def pieces(mesh):
    """The committed collision piece paths of one mesh, from the manifest, in order."""
    with open(MANIFEST) as f:
        outputs = json.load(f)["outputs"]
    names = sorted(n for n in outputs if n.startswith(mesh[:-4] + "_"))
    return [os.path.join(COLLISION_DIR, n) for n in names]


def recipe(settings=None):
    """What the pieces are a function of: input hashes, settings, library versions."""
    import importlib.metadata as md
    return {"inputs": {m: _sha(os.path.join(VISUAL_DIR, m)) for m in MESHES},
            "settings": settings or SETTINGS,
            "libraries": {lib: md.version(lib) for lib in ("coacd", "trimesh")}}


def decompose(out_dir=COLLISION_DIR, settings=None, log=print):
    """Runs CoACD on every mesh and writes the pieces and their manifest into out_dir."""
    import coacd
    import trimesh
    settings = settings or SETTINGS
    coacd.set_log_level("error")
    os.makedirs(out_dir, exist_ok=True)
    for old in os.listdir(out_dir):
        if old.endswith(".obj"):
            os.remove(os.path.join(out_dir, old))
    outputs = {}
    for mesh in MESHES:
        src = trimesh.load(os.path.join(VISUAL_DIR, mesh))
        parts = coacd.run_coacd(coacd.Mesh(src.vertices, src.faces), **settings[mesh])
        hulls = [trimesh.Trimesh(v, f) for v, f in parts]  # CoACD gives hulls
        hulls.sort(key=lambda h: tuple(h.centroid.round(6)))  # a stable order
        for i, h in enumerate(hulls):
            name = piece_name(mesh, i)
            h.export(os.path.join(out_dir, name), file_type="obj", include_normals=False)
            outputs[name] = _sha(os.path.join(out_dir, name))
        log("%s: %d pieces, %d vertices, hull volume %.3f of the mesh's"
            % (mesh, len(hulls), sum(len(h.vertices) for h in hulls),
               sum(h.volume for h in hulls) / src.volume))
    manifest = dict(recipe(settings), outputs=outputs)
    with open(os.path.join(out_dir, "pieces.json"), "w") as f:
        json.dump(manifest, f, indent=1, sort_keys=True)
        f.write("\n")
    return manifest


def stale():
    """Reasons the committed pieces do not match their recipe (empty when current)."""
    if not os.path.exists(MANIFEST):
        return ["no %s" % MANIFEST]
    with open(MANIFEST) as f:
        manifest = json.load(f)
    reasons = []
    now = recipe()
    for key in ("inputs", "settings", "libraries"):
        if manifest.get(key) != json.loads(json.dumps(now[key])):
            reasons.append("%s changed" % key)
    on_disk = sorted(n for n in os.listdir(COLLISION_DIR) if n.endswith(".obj"))
    if on_disk != sorted(manifest["outputs"]):
        reasons.append("piece files differ from the manifest's list")
    for name, sha in manifest["outputs"].items():
        path = os.path.join(COLLISION_DIR, name)
        if os.path.exists(path) and _sha(path) != sha:
            reasons.append("%s edited" % name)
    return reasons


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="exit 1 if the pieces are stale")
    args = ap.parse_args(argv)
    if args.check:
        reasons = stale()
        if reasons:
            print("stale collision pieces (%s): run python -m sake_sim.model.decompose"
                  % "; ".join(reasons))
            return 1
        return 0
    decompose()
    return 0


if __name__ == "__main__":
    sys.exit(main())
