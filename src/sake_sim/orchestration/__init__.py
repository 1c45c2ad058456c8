"""Orchestration: what runs the gripper's mechanism on an engine.

The controller (one gripper on one backend: driver, servo, Algorithm 1, the
mount), the thread-safe Simulation the node and the Python API drive, the
pacing against the wall clock, the standard grasp trial and its metrics (which
the comparison and the learning environment share), and the parallel sweep.
"""
