"""Algorithm 1 of the paper: simulated underactuation for one finger, one step.

The servo's reference ``newPos`` is the finger's total closure (base + tip).
Closing, the base follows it until the base proximity sensor fires; then the
tip takes the rest; when the tip sensor fires too, both press. Opening, the
tip opens first, then the base.

Readings of the printed pseudocode (each marked ``PAPER SLIP`` below):

0. ``posOfBase`` and ``posOfTip`` are *inputs* (line 1): the measured joint
   angles. The assignments ``posOfX <-`` set the joint *targets*. Read with one
   variable for both, line 18 would make the press remainder of lines 21-24
   (``newPos - posOfBase - posOfTip``) always zero; read this way it is the
   closure still missing, split half and half between base and tip.
1. Lines 4 and 6 write ``opening == true/false``; assignments are meant.
2. Line 3 tests ``currentPos < newPos`` for opening. In the paper's own scale
   (0 open, 100 closed) that would be closing; the test is only right in the
   driver's scale (100 = open). In closure terms: opening = newPos < currentPos.
3. Line 2 resets ``opening`` every step, so a step with newPos == currentPos
   would fall into the closing branch half-way through an opening (and move
   the base). We keep the last direction when the reference does not move.
4. Line 9 tests ``posOfTip < 0`` for "tip completely opened"; a measured angle
   at the open stop is 0 give or take the contact solver, so we test
   ``posOfTip <= TIP_OPEN_TOLERANCE``. A tip that cannot get there (it rests on
   something) would keep the base closed for ever, so a tip held more than
   TIP_PUSHED_TOLERANCE off its opening target hands the rest of the opening to
   the base (``newPos - posOfTip``): the tendon's slack lets any joint open.
5. Where a branch does not assign a joint (the base in lines 17-18), its
   target stays as it was, as a V-REP joint keeps its last target.
6. The paper counts a finger's closure as base + tip in one unit. Here newPos
   is the tendon's closure (gripper/tendon.py), ``w_b base + w_t tip`` with the
   pulleys' weights (w_b + w_t = 2): "newPos - posOfBase" is the closure still
   missing, turned into the tip's angle through its pulley, and the press
   remainder is split half and half in angle (which gives exactly the remainder).

Two additions. 1 (``BASE_RESISTANCE_LAG``): our sensors never fire on the
gripper's own links, so the bases meeting each other in a close with no
object would never hand over to the tips. The real mechanism hands over when
the base "hits a resistance" (PAPER II-C), so a base that lags its target by
more than the threshold, or whose target is at the joint limit, or whose tip
is pushed off its target (``TIP_PUSHED_TOLERANCE``: the finger's end met something),
counts as stopped too (latched until the next opening).
2 (``ON_CLOSED_STOP``): when the base's sensor stopped it (short of the object:
the paper's sensors fire before touch) and the tip then reaches its closed stop
before its own sensor fires, that counts as the tip's sensor firing, and the press
of lines 21-24 follows. Without it such a finger never moved again once its tip
had curled past the object in free air: it stood open (SAKE's meshes on the 102 mm
coffee can, the palm 5 mm above it: 4/20 held). The mechanism does the same: once
the tip gives no more way, the tendon closes the base until it meets the object.
A base stopped by resistance already touches: Algorithm 1 keeps holding it (a
pinched pipe, whose tip slid onto its stop, held 1.25 kg instead of 3.5 kg when
such bases pressed on too).
"""
from sake_sim.gripper import params as P
from sake_sim.gripper import tendon

_WB, _WT = tendon.BASE_WEIGHT, tendon.TIP_WEIGHT


def _clip(x):
    return P.JOINT_LOWER if x < P.JOINT_LOWER else P.JOINT_UPPER if x > P.JOINT_UPPER else x


class FingerUnderactuation:
    """Algorithm 1's state for one finger: the base and tip joint targets (rad)."""

    __slots__ = ("base", "tip", "current", "opening", "base_stopped", "base_sensed", "phase")

    def __init__(self, base=0.0, tip=0.0):
        self.reset(base, tip)

    def reset(self, base, tip):
        """Starts from the given joint angles (after a release, or at load)."""
        self.base = _clip(base)
        self.tip = _clip(tip)
        self.current = tendon.finger_closure(self.base, self.tip)  # Algorithm 1's currentPos
        self.opening = False
        self.base_stopped = False  # latched: the base met something while closing
        self.base_sensed = False  # latched with it: its sensor stopped it, short of touch
        self.phase = "idle"

    def step(self, new_pos, base_angle, tip_angle, base_sensor, tip_sensor):
        """One time step. Returns the (base, tip) joint targets.

        Args:
          new_pos: the reference closure newPos, rad.
          base_angle, tip_angle: measured joint angles posOfBase, posOfTip, rad.
          base_sensor: the base link's proximity sensor fires (proxSensorBase).
          tip_sensor: the tip link's proximity sensor fires (proxSensorTip).
        """
        # The tendon's arithmetic (SLIP 6) counts each joint within its travel: one pushed
        # past a stop (the floor held a base 0.18 rad past its open stop on DART, whose
        # stop is lifted while a motor drives off it) neither gives nor takes closure;
        # unclipped, that base handed its tip 0.24 rad of closure in an open.
        base_angle, tip_angle = _clip(base_angle), _clip(tip_angle)
        if new_pos < self.current:  # lines 3-6, PAPER SLIPS 1-3
            self.opening = True
        elif new_pos > self.current:
            self.opening = False
        self.current = new_pos
        if self.opening:
            self.base_stopped = self.base_sensed = False
            if tip_angle <= P.TIP_OPEN_TOLERANCE:  # line 9, PAPER SLIP 4
                self.base = _clip(new_pos / _WB)  # line 11, PAPER SLIP 6
                self.tip = P.JOINT_LOWER  # line 13
                self.phase = "open_base"
            else:
                self.tip = _clip((new_pos - _WB * base_angle) / _WT)  # line 15, SLIP 6
                # The base keeps its target (SLIP 5) but an opening never drives it
                # further closed: a target left ahead of a blocked base would snap
                # the base shut once the tip lets go of the object.
                self.base = min(self.base, base_angle)
                if tip_angle - self.tip > P.TIP_PUSHED_TOLERANCE:
                    # A tip held closed off its target (resting on an object, or short of
                    # the tolerance above its stop): the tendon's slack goes to the base,
                    # which opens by what the tip cannot (held at its target, the base
                    # would never open and the finger would stay closed).
                    self.base = min(self.base, _clip((new_pos - _WT * tip_angle) / _WB))
                self.phase = "open_tip"
            return self.base, self.tip
        if not self.base_stopped:
            if base_sensor:
                self.base_stopped = True  # target stays: the sensor fired just before touch
                self.base_sensed = True
            elif (self.base - base_angle > P.BASE_RESISTANCE_LAG or self.base >= P.JOINT_UPPER
                  or abs(self.tip - tip_angle) > P.TIP_PUSHED_TOLERANCE):
                self.base_stopped = True
                self.base = _clip(base_angle)  # resisted: stop where it is, do not push on
        if self.base_stopped:  # line 17
            # A tip on its closed stop beyond a base its sensor stopped short (ADDITION 2).
            if tip_sensor or (self.base_sensed and tip_angle >= P.ON_CLOSED_STOP):  # 19-24, SLIP 0
                rest = new_pos - _WB * base_angle - _WT * tip_angle  # SLIP 6
                self.base = _clip(0.5 * rest + base_angle)  # half each: _WB + _WT = 2
                self.tip = _clip(0.5 * rest + tip_angle)
                self.phase = "press"
            else:
                self.tip = _clip((new_pos - _WB * base_angle) / _WT)  # line 18, SLIP 6
                self.phase = "close_tip"
        else:
            self.base = _clip(new_pos / _WB)  # line 26, SLIP 6
            self.phase = "close_base"
        return self.base, self.tip
