"""Object files are checked at load (file and field named), and at run time a
thrown or vanished object is a divergence, recovered like the joints' (real engines)."""
import math

import pytest

from sake_sim import backends
from sake_sim.gripper import params as P
from sake_sim.scenes import named, objects, validate
from sake_sim.orchestration.simulation import Simulation

CUBE = """<?xml version="1.0"?>
<robot name="cube">
  <link name="body">
    <inertial><origin xyz="{com}" rpy="0 0 0"/><mass value="{mass}"/>
      <inertia ixx="{ixx}" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="{size}"/></geometry></collision>
  </link>
</robot>
"""
GOOD = dict(com="0 0 0", mass="0.2", ixx="1e-4", size="0.05 0.05 0.05")


def cube(tmp_path, **bad):
    path = tmp_path / "cube.urdf"
    path.write_text(CUBE.format(**dict(GOOD, **bad)))
    return str(path)


def test_a_sane_object_file_loads(tmp_path):
    validate.check_urdf(cube(tmp_path))


@pytest.mark.parametrize("bad, field", [
    (dict(mass="inf"), "mass"), (dict(mass="-0.3"), "mass"), (dict(mass="nan"), "mass"),
    (dict(mass="0"), "mass"), (dict(mass="5000"), "mass"),
    (dict(ixx="nan"), "inertia"), (dict(ixx="-1e-4"), "inertia"),
    (dict(size="nan 0.05 0.05"), "box size"), (dict(size="50 50 50"), "box size"),
    (dict(size="0.05 0.05"), "box size"), (dict(com="nan 0 0"), "centre of mass"),
])
def test_a_bad_object_file_is_refused_naming_file_and_field(tmp_path, bad, field):
    path = cube(tmp_path, **bad)
    with pytest.raises(validate.ObjectFileError) as e:
        Simulation({"main": [1]}, engine="bullet", scene=named.scene_for(path))
    assert path in str(e.value) and field in str(e.value) and "'body'" in str(e.value)


def test_a_bad_primitive_is_refused():
    bad = objects.ObjectSpec("can", "cylinder", (0.066, math.nan), 0.3)
    with pytest.raises(validate.ObjectFileError, match=r"'can'.*size\[1\]"):
        validate.check_scene(objects.Scene([bad]))
    with pytest.raises(validate.ObjectFileError, match="mass"):
        validate.check_scene(objects.Scene([objects.ObjectSpec("b", "sphere", (0.05,), -1.0)]))


@pytest.mark.parametrize("engine, where", [
    ("bullet", (30.0, 0.0, 0.05)), ("bullet", (0.0, 0.0, -40.0)), ("bullet", (math.nan, 0.0, 0.05)),
    # (DART itself replaces a non-finite transform by the identity, with a warning)
    ("dart", (30.0, 0.0, 0.05)), ("dart", (0.0, 0.0, -40.0))])
def test_a_vanished_object_is_a_divergence_and_the_world_is_reset(engine, where):
    sim = Simulation({"main": [1]}, engine=engine, scene=named.scene_for("soup_can"))
    try:
        g = sim.grippers["main"]
        sim.run(0.1)
        g.backend.set_object_pose("soup_can", where)
        sim.step()
        assert g.faults and "soup_can" in g.faults[-1][1]
        (x, y, z), _ = g.backend.object_pose("soup_can")
        assert abs(x) < 1e-3 and abs(y) < 1e-3 and z == pytest.approx(0.0505, abs=1e-3)
        sim.run(0.5)  # and it keeps stepping
        assert len(g.faults) == 1
    finally:
        sim.close()


@pytest.mark.parametrize("engine", ["bullet", "dart"])
def test_a_knocked_over_can_stops_rolling(engine):
    """Rolling resistance (without it a rolling can goes 57-105 m on Bullet)."""
    sim = Simulation({"main": [1]}, engine=engine, scene=named.scene_for("soup_can"))
    try:
        b = sim.grippers["main"].backend
        # lying on its side (axis along y), rolling along x at 0.3 m/s (a fingertip's speed)
        b.set_object_pose("soup_can", (0.3, 0.0, 0.034), (0.7071068, 0.0, 0.0, 0.7071068))
        if engine == "bullet":
            b.client.resetBaseVelocity(b._objects["soup_can"], (0.3, 0.0, 0.0), (0.0, 0.3 / 0.033, 0.0))
        else:
            sk = b._objects["soup_can"]
            v = sk.getVelocities()
            v[:] = 0.0
            v[1], v[3] = 0.3 / 0.033, 0.3  # world-ish spin about y and speed along x
            sk.setVelocities(v)
        sim.run(8.0)
        (x, y, z), _ = b.object_pose("soup_can")
        assert abs(x - 0.3) < 2.0, x  # free rolling: 2.4 m in 8 s (and 57-105 m in the issue)
        lin, ang = b.object_velocity("soup_can")
        assert math.hypot(*lin) < 0.5 * 0.3  # slowed down
    finally:
        sim.close()


def test_bullet_gives_rolling_friction_rows_only_to_sequential_impulses():
    """Under the exact MLCP solver an angular damping carries the objects' rolling
    resistance, and the Dantzig backend creates no rolling or spinning friction rows (they
    cost 15-18 % of a step). With Bullet's friction cone on, the MLCP left such rows out of
    its problem (a rolling can's path came out bit for bit equal with them); with the cone
    off (bullet.py, _CONE_FRICTION) it solves them, so leaving them out is a choice: the
    same can then rolls millimetres further in half a second. Sequential impulses keep
    them."""
    def rolling_can(solver, rows):
        b = backends.create("bullet", solver=solver)
        try:
            b.load(named.scene_for("soup_can"))
            body = b._objects["soup_can"]
            rolling = b.client.getDynamicsInfo(body, -1)[6]
            if rows:
                b.client.changeDynamics(body, -1, rollingFriction=P.OBJECT_ROLLING_FRICTION,
                                        spinningFriction=P.OBJECT_SPINNING_FRICTION)
            b.set_object_pose("soup_can", (0.3, 0.0, 0.034), (0.7071068, 0.0, 0.0, 0.7071068))
            b.client.resetBaseVelocity(body, (0.3, 0.0, 0.0), (0.0, 0.3 / 0.033, 0.0))
            path = []
            for _ in range(50):
                b.step(10)
                path.append(b.object_pose("soup_can")[0])
            return rolling, path
        finally:
            b.close()

    rolling, without = rolling_can("dantzig", rows=False)
    assert rolling == 0.0
    with_rows = rolling_can("dantzig", rows=True)[1]
    assert max(math.dist(a, b) for a, b in zip(with_rows, without)) > 1e-3  # the rows act
    assert rolling_can("si", rows=False)[0] == pytest.approx(P.OBJECT_ROLLING_FRICTION)
