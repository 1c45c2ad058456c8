# Two objects: a URDF pipe under the gripper and a YCB can beside it, turned.
palm_clearance: 0.01
objects:
  - object: pipe_90mm.urdf
    position: [0.0, 0.0]
    yaw: 0.5
  - object: soup_can
    name: can
    position: [0.15, 0.05]
    yaw: 1.0
