from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(
    packages=["sake_sim", "sake_sim.gripper", "sake_sim.backends", "sake_sim.scenes",
              "sake_sim.ros", "sake_sim.compare", "sake_sim.model"],
    package_dir={"": "src"},
))
