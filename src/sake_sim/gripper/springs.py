"""The fingers' torsion springs (HW: SAKE's MuJoCo rates; PAPER II-C: they hold the fingers open)."""
from sake_sim.gripper import params as P

#: Per joint in names.FINGER_JOINTS order (base 1, tip 1, base 2, tip 2), N m/rad.
RATES = (P.BASE_SPRING_RATE, P.TIP_SPRING_RATE, P.BASE_SPRING_RATE, P.TIP_SPRING_RATE)


def spring_torque(q, rate):
    """Torsion spring with preload toward the open stop, N m (closing positive)."""
    return -rate * (q - P.SPRING_REST_ANGLE) - P.SPRING_PRELOAD
