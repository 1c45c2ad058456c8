#!/usr/bin/env python3
"""The simulator node (interface A, DART) plus a test-only service that throws the
scene's object at 900 m/s: a real divergence, found by the backend's object check, for
the divergence recovery test (nothing in the simulator itself is patched)."""
import rospy
from std_srvs.srv import Empty, EmptyResponse

from sake_sim.ros.node import SimNode


def main():
    rospy.init_node("ezgripper")
    node = SimNode()

    def throw(_req):
        g = next(iter(node.sim.grippers.values()))
        with g.lock:
            b = g.backend
            body = b._objects[b.scene.objects[0].name]  # DART: a free joint's skeleton
            v = body.getVelocities()
            v[3:] = (0.0, 0.0, 900.0)  # free joint: rotation, then translation
            body.setVelocities(v)
        return EmptyResponse()

    rospy.Service("/test/throw_object", Empty, throw)
    node.run()


if __name__ == "__main__":
    main()
