"""Every number of the EZGripper model, in SI units (REP 103), with its source.

This module is the single source of truth: the URDF in ``urdf/`` is generated
from it (``python -m sake_sim.model.build_urdf``), the core and both engine
backends import from it. Sources are abbreviated:

* HW  - ``../shared/reference/ezgripper-hardware.md`` (SAKE's URDF, measured
  mesh extents, SAKE's MuJoCo model, the servo data sheet).
* DRV - ``../shared/reference/ezgripper-driver.md`` (the real ROS driver).
* PAPER - Thiem et al., "Simulation of the underactuated Sake Robotics Gripper
  in V-REP".
* CHOSEN - a value chosen for this simulator; the comment says why.
* MEASURED / FITTED - measured on this model by the command named, or fitted to
  the one fact named.
"""
import math

# --------------------------------------------------------------------------
# Kinematics (HW, SAKE URDF ezgripper_dual_gen2_articulated)
# --------------------------------------------------------------------------
PREFIX = "left"  # HW: SAKE's standalone model uses the prefix "left".

#: Joint travel of every finger joint, radians; 0 = open (flat, 180 deg), + closes. HW.
JOINT_LOWER = 0.0
JOINT_UPPER = 1.94
#: A joint at or past this angle sits on its closed stop, rad. CHOSEN: 5 mrad short of
#: the stop, for the engines' stop slop.
ON_CLOSED_STOP = JOINT_UPPER - 0.005
#: SAKE's URDF's joint velocity limit, rad/s (HW); the model's own is JOINT_VELOCITY_LIMIT.
SAKE_URDF_VELOCITY_LIMIT = 3.67

#: Knuckle (palm -> L1) origins in the palm frame, m, and rpy, rad. HW.
KNUCKLE_XYZ = ((0.072569, 0.03, 0.0), (0.072569, -0.03, 0.0))
KNUCKLE_RPY = ((-1.5708, 0.0, 1.57075), (1.5708, 0.0, -1.57075))
#: L1 -> L2 joint origin in the L1 frame, m. HW.
TIP_JOINT_XYZ = (0.052, 0.0, 0.0)

# Link boxes from the measured mesh extents (HW), each (min, max) per axis in
# the link's own frame. The inner (gripping) face of a finger link is its -z face.
PALM_EXTENT = ((0.0, 0.0865), (-0.0408, 0.0408), (-0.0503, 0.0248))
BASE_LINK_EXTENT = ((-0.0092, 0.0610), (-0.015, 0.015), (-0.0117, 0.0108))
TIP_LINK_EXTENT = ((-0.0120, 0.0574), (-0.015, 0.015), (-0.0113, 0.0108))

# --------------------------------------------------------------------------
# Masses (HW). Inertias are computed from the boxes in sake_sim.model.
# --------------------------------------------------------------------------
PALM_MASS = 0.3  # kg, SAKE URDF
FINGER_LINK_MASS = 0.025  # kg, SAKE URDF, each of L1 and L2

# --------------------------------------------------------------------------
# Springs and damping (HW, SAKE MuJoCo model, newest "measured" values)
# --------------------------------------------------------------------------
BASE_SPRING_RATE = 0.00593  # N m/rad, palm-L1 torsion spring. HW (provisional).
TIP_SPRING_RATE = 0.00771  # N m/rad, L1-L2 torsion spring. HW (provisional).
#: Spring rest angle: the springs hold the fingers straight open. PAPER II-C.
SPRING_REST_ANGLE = 0.0
#: Spring preload at the open stop, N m. HW mentions a preload but gives no
#: number. CHOSEN: the gripper hangs palm down, and the fingers' own weight
#: (50 g at ~55 mm from the knuckle: up to 0.027 N m) must not close them, as it
#: does not on the real gripper; with the rates above alone a released finger
#: sags to ~60 deg. 0.04 N m holds them flat with margin.
SPRING_PRELOAD = 0.04
#: Viscous damping of the finger joints, N m s/rad, at the palm-L1 joint with the
#: finger straight. CHOSEN: the most damping at which the springs still open the
#: fingers as fast as the servo pays the tendon out (an open goal from closed, Bullet:
#: 0.62 s at 0 and at 0.01, 0.79 s at 0.02, 1.49 s at 0.05). SAKE's MuJoCo model has
#: 0.05 (HW), but over its own springs (BASE_SPRING_RATE) that is a time constant of
#: 8 s: its fingers could not follow the servo open. The damping is mass-proportional:
#: a force -k m v on each finger link's centre of mass (v relative to the palm), i.e.
#: the joint damping matrix k sum(m J^T J) over the links; geometry.finger_damping
#: derives the rate k from this figure, and the L1-L2 joint then gets k times its
#: link's m r^2 (~0.0008). Why not a joint damping: Bullet applies one once per
#: 10-substep call, unstable on the tip's inertia (dt b / I > 2 from b ~ 0.005 at
#: 10 ms); what it applies every substep, stable at any inertia, is this damping of
#: the links' velocities. DART leaves it out: its implicit joint damping lets a servo
#: at its torque limit hold past that limit (backends/dart.py), and its held grips are
#: still without it. What it is for: held between the tendon's torque limits the
#: fingers traded angle between base and tip undamped on Bullet (its hold jitter,
#: README); the servo's own back-EMF damping acts on the tendon's length, which that
#: trade keeps.
JOINT_DAMPING = 0.01

# --------------------------------------------------------------------------
# Contact (CHOSEN unless stated)
# --------------------------------------------------------------------------
#: Finger pad friction. SAKE's MuJoCo uses 5.0 (pads) / 3.0 (links) to make up
#: for MuJoCo's soft contacts; rubber pads on cardboard or tin are ~1.
FINGER_FRICTION = 1.0
OBJECT_FRICTION = 0.8
FLOOR_FRICTION = 0.6
#: Rolling resistance of an object on the floor: the lever b of the resisting torque
#: b * N, m. b = c r with the dimensionless coefficient c: Wikipedia "Rolling
#: resistance" lists c = 0.001-0.002 for steel wheels on rails and 0.010-0.015 for car
#: tyres on concrete. CHOSEN c = 0.01 (a tin can or ball on a table is neither rigid
#: steel on steel nor a tyre) on the soup can's radius (33 mm): b = 0.33 mm. Without
#: it, a knocked-over can rolls 57-105 m on Bullet.
OBJECT_ROLLING_FRICTION = 0.01 * 0.033
#: Spinning (torsional) resistance about the contact normal, m. CHOSEN: the same lever.
OBJECT_SPINNING_FRICTION = OBJECT_ROLLING_FRICTION
#: DART has no rolling resistance (dartpy 6.20's DynamicsAspect offers friction,
#: restitution and slip only): an object's free joint gets a rotational damping that
#: gives the same torque as the rolling resistance of its weight at this spin, rad/s.
#: CHOSEN: a can rolling at ~3 cm/s, where Bullet's rolling friction stops it.
OBJECT_ROLLING_REFERENCE_SPIN = 1.0

# --------------------------------------------------------------------------
# Proximity sensors (PAPER II-B.2 and II-D: they fire slightly before touch)
# --------------------------------------------------------------------------
#: Detection range measured from the inner face, m. CHOSEN: > Bullet's ~1 mm
#: collision margin so it fires before contact, small enough not to stop the
#: base far from the object.
PROXIMITY_RANGE = 0.006
#: Sensor ray origins along each link's x axis, as fractions of the face length:
#: a row of rays stands in for V-REP's sensor volume. CHOSEN.
PROXIMITY_RAY_FRACTIONS = (0.2, 0.5, 0.8)
#: Rays start this far inside the face so a touching object is still hit. CHOSEN.
PROXIMITY_RAY_INSET = 0.001
#: Sensor sampling period, s. CHOSEN: IR proximity sensors sample at ~50-250 Hz;
#: a face moving at the reference's top speed (JOINT_VELOCITY_LIMIT, at most
#: 5 cm from its joint) travels < 4 mm per 20 ms sample, inside the range, so a
#: sensor still fires before touch. The ray casts are the stack's largest cost
#: (3 rays a sensor; ~40 us a sample of all four on DART, hot): 50 Hz halves it,
#: and only the sensors Algorithm 1 reads are sampled (controller.sensors_read).
PROXIMITY_PERIOD = 0.02

# --------------------------------------------------------------------------
# Servo (HW: Dynamixel MX-64AR) and the driver's scales (DRV)
# --------------------------------------------------------------------------
SERVO_STALL_TORQUE = 6.0  # N m at 12 V. HW.
SERVO_TICKS_PER_TURN = 4096  # HW.
DRIVER_FULL_TRAVEL_TICKS = 2500  # ticks from closed (zero) to open. HW/DRV.
DRIVER_TORQUE_LIMIT_FULL = 800  # torque limit register at 100 % effort. DRV.
DRIVER_TORQUE_LIMIT_MAX = 1023  # register full scale. HW.
#: Holding torque after every move: min(13 %, effort), as a fraction. DRV.
HOLDING_EFFORT_FRACTION = 0.13

#: The finger's total closure (base + tip, Algorithm 1's newPos) with every joint on
#: its closed stop, rad: the tendon coordinate's range (gripper/tendon.py). PAPER II-D
#: counts the command in "all possible radians of the finger": base and tip travel
#: together. A free close never gets there: the fingertips meet first (STROKE_CLOSURE).
CLOSURE_MAX = 2.0 * JOINT_UPPER

#: The driver's calibration (DRV, libezgripper): a torque-mode close with goal torque
#: 100 of 1023 under a torque limit of 500, for CALIBRATION_DURATION; the position it
#: stopped at becomes the servo's zero (command.Stroke).
DRIVER_CALIBRATION_GOAL_TORQUE = 100
DRIVER_CALIBRATION_TORQUE_LIMIT = 500
SERVO_NO_LOAD_SPEED = 2.0 * math.pi * 63.0 / 60.0  # rad/s of the servo's output shaft, 63 rpm at 12 V. HW.
#: The servo's stroke: the driver's 2500 ticks from closed (zero) to open, rad of the shaft. HW/DRV.
SERVO_STROKE = 2.0 * math.pi * DRIVER_FULL_TRAVEL_TICKS / SERVO_TICKS_PER_TURN
#: The servo's torque limit at 100 % effort, N m at the shaft: the stall torque at the
#: driver's torque-limit register 800 of 1023 (DRV; the register caps the PWM).
SERVO_TORQUE_AT_FULL_EFFORT = SERVO_STALL_TORQUE * DRIVER_TORQUE_LIMIT_FULL / DRIVER_TORQUE_LIMIT_MAX
#: A DC motor's torque falls linearly from stall to zero at no-load speed: at a PWM
#: command worth tau of stall torque it gives tau - b * speed (back-EMF), with
#: b = stall torque / no-load speed, N m s/rad at the shaft (~0.91).
SERVO_MOTOR_DAMPING = SERVO_STALL_TORQUE / SERVO_NO_LOAD_SPEED

# --------------------------------------------------------------------------
# The tendon (HW: SAKE's MuJoCo model, SAKErobotics/MuJoCo_ezgripper_sim 9163531)
# --------------------------------------------------------------------------
#: Moment arm of the tendon at the palm-L1 (base) joint, m: the palm pulley's
#: radius, 6 mm, at the knuckle. HW (their model, provisional).
BASE_PULLEY_RADIUS = 0.006
#: Moment arm at the L1-L2 (tip) joint, m: the L2 pulley, radius 4.63 mm, at that joint. HW.
TIP_PULLEY_RADIUS = 0.00463
#: Where a calibration's close stops, the servo's zero, per (engine, model): the tendon
#: closure, rad. MEASURED: ``python bench/calibration.py`` (a calibration on each engine
#: and model; test_calibration.py checks each within CALIBRATED_ZERO_TOLERANCE). The
#: fingertips meet with the tips on their closed stops and the bases near 1 rad, 72-74 %
#: of CLOSURE_MAX. A servo that is not calibrated (calibrate_on_start:=false) starts
#: with its model's zero from this table, so its percent agrees with a calibrated one.
CALIBRATED_ZERO = {
    ("bullet", "boxes"): 2.809, ("bullet", "mesh"): 2.866, ("bullet", "raw-mesh"): 2.868,
    ("dart", "boxes"): 2.810, ("dart", "mesh"): 2.809, ("dart", "raw-mesh"): 2.809,
    # MuJoCo's mesh fingers end interlocked (finger 1's tip behind finger 2's base link,
    # the bases at 1.64 and 1.26 rad), where Bullet's come back to 1.04 rad each
    ("mujoco", "boxes"): 2.815, ("mujoco", "mesh"): 3.312, ("mujoco", "raw-mesh"): 3.317,
}
#: A calibration finds its table zero within this, rad of closure (~1 % of the stroke).
#: CHOSEN: the engines settle the pressed fingertips to a few mrad.
CALIBRATED_ZERO_TOLERANCE = 0.03
#: The closure of the servo's whole stroke, closed (the zero) to open, rad: the
#: reference model's calibrated zero (box model, Bullet). The driver's 2500 ticks
#: (SERVO_STROKE) span it (DRV: zero = a torque close's stop, zero + 2500 = "maximum
#: open position"), so the spool's ratio rests on it.
STROKE_CLOSURE = CALIBRATED_ZERO[("bullet", "boxes")]
#: The servo's shaft turns this many radians per radian of finger closure (the
#: tendon.py coordinate): its 2500-tick stroke covers the closure from the fingertips
#: pressed together to open, STROKE_CLOSURE (not the joint limits' CLOSURE_MAX, which a
#: close never reaches). So the spool's radius is r_mean / SERVO_TURN_PER_CLOSURE
#: (~3.9 mm), a full no-load stroke takes SERVO_STROKE / SERVO_NO_LOAD_SPEED = 0.58 s as
#: HW derives, and 0.74 s at the driver's 100 % effort (its PWM cap, 800 of 1023).
SERVO_TURN_PER_CLOSURE = SERVO_STROKE / STROKE_CLOSURE
#: Share of the servo's pull that reaches the finger joints through the tendon's route,
#: a fraction: the wire runs over two palm pegs and three pulleys per finger (HW, SAKE's
#: routing), and a wire dragged over pins loses tension to friction (the capstan
#: equation, e^(-mu theta): mu ~0.15 over ~3 rad of wrap gives ~0.64). FITTED to one
#: fact: SAKE's 35 N grip force (HW) at 100 % effort. The servo's torque (data sheet,
#: at its output shaft) over the spool of this stroke gives 55 N without it, which no
#: real tendon delivers; so the grip force is matched here, not predicted, and the
#: payloads remain the model's predictions.
TENDON_EFFICIENCY = 0.64
#: Efficiency of the servo's gear train driven backwards (the tendon back-driving the
#: motor), a fraction. The transmission passes the motor's torque to the tendon when
#: the motor drives; back-driven, a lossy gear train holds up to motor torque /
#: efficiency before it slips (the stuck band of a gear with friction). FITTED to
#: one fact: SAKE rates its payloads (HW: 5 kg wrapped, 2.5 kg pinched) under its own
#: driver, which drops to a holding torque of 13 % after every move (DRV); for the
#: grip a full-torque close made to survive that drop, the band must reach
#: 1 / 0.13 of the holding torque: an efficiency of at most 0.13. The largest value
#: that does so is taken. Every payload and force figure of bench/fidelity.py is then
#: a prediction of the model (servo data sheet, pulley radii, this one number).
#: (A self-locking worm drive has <= 0.5; a 200:1 spur train with the motor's own
#: friction reflected through it is in this range only together with the tendon's
#: friction over its pulleys: the number stands for the whole transmission.)
SERVO_BACKDRIVE_EFFICIENCY = HOLDING_EFFORT_FRACTION
#: The gear train sticks when the tendon's load exceeds the motor's torque by this
#: ratio (read back through the engine: the joints' motors pull with the limits of
#: the last period). CHOSEN: above the engines' solver slop on a limit (< 2 %).
GEAR_STICK_RATIO = 1.02
#: Stuck, it drives again after this many control periods in a row with the load
#: below the motor's torque. CHOSEN: 0.1 s; a single period's dip of the read-back
#: load must not release a grip.
GEAR_RELEASE_PERIODS = 10
#: Friction of the servo back-driven through its 200:1 gears, per joint, N m: all a
#: released servo resists with, and the least a powered one does. HW gives no
#: figure. CHOSEN: the springs must still open a released gripper fully (the driver:
#: "the springs open the fingers passively"), against this and the fingers' own
#: weight: SPRING_PRELOAD (0.04) less the weight's largest torque (0.027) leaves
#: 0.013; 0.01. (It was 0.02, half the preload: the fingers then stopped at ~0.4 rad
#: once the joints' damping took away the momentum that had flung them open.)
SERVO_BACKDRIVE_FRICTION = 0.01
#: The servo's gear ratio. HW (MX-64AR: 200:1).
SERVO_GEAR_RATIO = 200.0
#: The servo's rotor inertia, kg m^2, at the motor. HW gives no figure. CHOSEN: the order
#: of a coreless DC motor of the MX-64's size (17-22 mm coreless motors list 0.5-1.5 g cm^2,
#: 0.5-1.5e-7 kg m^2). Reflected through the gears (times the ratio squared, 4e-3 kg m^2 at
#: the shaft) it is what a released servo's springs must turn to open the fingers: the
#: fingers' own 25 g links are a hundredth of it, and without it a released, curled
#: fingertip was flung open at 50-100 rad/s (DART's divergence under the fuzz).
SERVO_ROTOR_INERTIA = 1.0e-7
#: Fastest a finger joint can turn, rad/s: the tip (the smaller pulley) alone at the
#: servo's no-load speed (~7.7). SAKE's URDF gives SAKE_URDF_VELOCITY_LIMIT, which its 63 rpm servo
#: exceeds on every joint through this tendon; the URDF carries this value instead.
JOINT_VELOCITY_LIMIT = SERVO_NO_LOAD_SPEED / SERVO_TURN_PER_CLOSURE * (
    0.5 * (BASE_PULLEY_RADIUS + TIP_PULLEY_RADIUS) / TIP_PULLEY_RADIUS)

# --------------------------------------------------------------------------
# Servo law gains (PAPER eq. 1-4), on the tendon closure. tau, the law's output,
# is the motor command (PWM) expressed as the stall torque it gives at the servo's
# shaft, N m; its unit of error is a radian of finger closure.
# --------------------------------------------------------------------------
#: Smallest effective inertia of one finger (base + tip), kg m^2: the smallest
#: eigenvalue of its 2x2 joint-space mass matrix at q = 0 (pybullet
#: calculateMassMatrix on the URDF; base and tip counter-rotating about the
#: tip's centre of mass). Against it the motor's back-EMF, reflected to a joint,
#: reaches its speed within one 1 ms step, which is why it is modelled as a velocity
#: source with a torque limit, solved implicitly by the engine (servo.py).
FINGER_MIN_INERTIA = 7.3e-6
#: Gains, CHOSEN. The motor turns the law's tau into closure speed tau / (b k) (k =
#: SERVO_TURN_PER_CLOSURE), so the loop's rate is KP / (b k) (~45 /s, as the
#: Dynamixel-class loop of the previous model) and a control period T is stable
#: while T KP / (b k) < 2 (0.45 at 10 ms).
SERVO_KP = 40.0  # N m/rad
SERVO_KD = 0.1  # N m s/rad: a light damping of the loop, well below b k (< b k for stability)
SERVO_KI = 20.0  # N m/(rad s): removes the springs' steady offset. CHOSEN.
#: The integral term never supplies more than this, N m at the shaft. CHOSEN: about
#: twice the steady load it is there for (the four springs' preload and rate through
#: the tendon, ~0.1 N m at the shaft).
SERVO_INTEGRAL_LIMIT = 0.2
#: Feed-forward of eq. 2. K_FF1 = b k, so the reference speed costs exactly the
#: back-EMF it meets; K_FF2 = 0, since the motor model has no inertia of its
#: own (neither engine models rotor inertia) and needs no torque to accelerate.
SERVO_KFF1 = SERVO_MOTOR_DAMPING * SERVO_TURN_PER_CLOSURE
SERVO_KFF2 = 0.0
#: Time the servo's reference takes to reach its top speed, s. CHOSEN: a DC motor
#: of this size spins up in tens of milliseconds; the real servo's goal jumps and its
#: loop saturates, so the reference is a trapezoid at the motor's top speed.
SERVO_SPIN_UP = 0.03
#: Guard for the literal eq. 3 (divides by q_dot): |q_dot| is floored here. rad/s.
LITERAL_VELOCITY_GUARD = 0.05

# --------------------------------------------------------------------------
# Underactuation (Algorithm 1) and driver timing
# --------------------------------------------------------------------------
#: A base link lagging its target by more than this is "resisted" (hit the
#: other finger or an object the sensor missed). CHOSEN; see algorithm1.py.
BASE_RESISTANCE_LAG = 0.05  # rad (the motor tracks a free reference within ~5 mrad)
#: A measured tip angle this close to its open stop counts as "completely
#: opened" (Algorithm 1 line 9). CHOSEN: a few times the solver's jitter.
TIP_OPEN_TOLERANCE = 0.02  # rad
#: While its base closes, a tip pushed this far off its target means the finger's
#: end met something (in a close without object: the other fingertip), so the
#: base stops there. CHOSEN: the same few times the solver's jitter.
TIP_PUSHED_TOLERANCE = 0.02  # rad
DRIVER_POLL_PERIOD = 0.1  # s, the driver compares servo readings this often. DRV.
DRIVER_MOTION_TIMEOUT = 5.0  # s, it stops waiting after this. DRV.
#: Two readings "match" within this, rad (the servo reports whole ticks:
#: 1 tick = STROKE_CLOSURE / 2500 ~ 1.1 mrad of closure; CHOSEN a few ticks).
DRIVER_STILL_TOLERANCE = 0.004
#: A finished position goal "reached" it within this closure error, rad (~1.8 % of the
#: stroke). CHOSEN.
REACHED_TOLERANCE = 0.05
CALIBRATION_DURATION = 4.0  # s, torque-mode close during calibration. DRV.
#: The calibration's close, N m at the servo's shaft: the goal torque under its limit. DRV.
CALIBRATION_TORQUE = SERVO_STALL_TORQUE * min(
    DRIVER_CALIBRATION_GOAL_TORQUE, DRIVER_CALIBRATION_TORQUE_LIMIT) / DRIVER_TORQUE_LIMIT_MAX
#: ... and the cap its torque limit puts on the motor's command, as stall torque, N m: the
#: register caps the PWM (DRV), so the servo closes at up to 500/1023 of its no-load
#: speed (~1.2 s for the stroke), well inside the calibration's 4 s.
CALIBRATION_PWM = SERVO_STALL_TORQUE * DRIVER_CALIBRATION_TORQUE_LIMIT / DRIVER_TORQUE_LIMIT_MAX
#: Interface B: success when |position - goal| < 0.1 rad, give up after 3 s. DRV.
NOETIC_GOAL_TOLERANCE = 0.1
NOETIC_TIMEOUT = 3.0
#: Interface B's knuckle angle scale, rad: open and closed. DRV.
NOETIC_OPEN = -1.5707
NOETIC_CLOSED = 0.27

# --------------------------------------------------------------------------
# Simulation
# --------------------------------------------------------------------------
PHYSICS_TIMESTEP = 0.001  # s. CHOSEN: contacts of 2 cm links; 2 ms quadrupled Bullet's penetration.
#: The control period: driver, reference, Algorithm 1 and the servo law run once
#: per period and the engine holds their commands for the steps in between, s.
#: CHOSEN: 100 Hz, the rate a Dynamixel-class servo loop needs here (T KP / b
#: = 0.45, above); the engines' implicit motors keep the contacts stable.
CONTROL_PERIOD = 0.01
#: Time constant of position servos built on the velocity motors (the lift and
#: the comparison's engine-servo baseline), s. CHOSEN: two control periods
#: (stable, T / tau = 0.5), fast against a one-second move.
POSITION_SERVO_TIME_CONSTANT = 0.02
GRAVITY = -9.81  # m/s^2
#: Lift (mount) axis travel, m, and its force and speed limits. CHOSEN.
LIFT_LOWER = -0.5
LIFT_UPPER = 0.5
LIFT_FORCE = 200.0  # N
LIFT_SPEED = 0.2  # m/s
#: A lift lagging its reference by more than this is blocked and stops there, m.
#: CHOSEN: the lift servo (feed-forward + POSITION_SERVO_TIME_CONSTANT) tracks a free
#: move within ~0.1 mm, and the palm or closed fingers landing on an object build
#: this lag within a few control periods (2 cm at LIFT_SPEED is 0.1 s).
LIFT_STALL_LAG = 0.005
#: ... or, moving down, presses a gripper link this deep into an object, m. CHOSEN:
#: a few times a held grasp's penetration (< 1 mm on both engines, see the comparison),
#: so a grasp being lowered onto the floor does not stop the lift; DART's lift never lags.
LIFT_STALL_PENETRATION = 0.003
#: Gap between the palm's front face and the top of the object the gripper is
#: placed over (lift = 0), m. CHOSEN: close, but not touching.
PALM_CLEARANCE = 0.005
#: Joint speeds above this are taken as divergence, rad/s. CHOSEN (~30x the limit).
DIVERGENCE_VELOCITY = 100.0
#: A finger joint this far past a stop is taken as divergence (and the world reset),
#: rad. CHOSEN: well above the stops' slop (< 0.25 rad seen when a lift crushed the
#: fingers, before it stopped on what blocks it); a fuzzed Bullet run once left a tip
#: folded 1 rad past its closed stop, where no open could bring it back.
JOINT_STOP_VIOLATION = 0.5
#: An object faster than this is taken as divergence, m/s; spinning faster, rad/s.
#: CHOSEN: the gripper moves it at < 1 m/s (LIFT_SPEED, a fingertip at the joint
#: limit), a dropped object reaches ~3 m/s from the lift's top; DART threw one at 888 m/s.
OBJECT_DIVERGENCE_SPEED = 20.0
OBJECT_DIVERGENCE_SPIN = 500.0
#: An object this far from the world's origin (any axis) has left the world, m.
#: CHOSEN: DART's floor is 10 m square; a knocked-over can rolls a few decimetres.
OBJECT_WORLD_BOUND = 5.0
