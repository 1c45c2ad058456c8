# Source me: the ROS environment for running sake_sim from this checkout.
_sake_here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export ROS_PACKAGE_PATH="$_sake_here${ROS_PACKAGE_PATH:+:$ROS_PACKAGE_PATH}"
export PATH="$_sake_here/.venv/bin:$PATH"
export VIRTUAL_ENV="$_sake_here/.venv"
# Debian's ROS tools run under /usr/bin/python3: they see our messages through PYTHONPATH.
export PYTHONPATH="$_sake_here/src:$_sake_here/gen${PYTHONPATH:+:$PYTHONPATH}"
export ROS_MASTER_URI="${ROS_MASTER_URI:-http://localhost:11311}"
export ROS_IP="${ROS_IP:-127.0.0.1}"
unset _sake_here
