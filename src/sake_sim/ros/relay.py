"""The relay: a process of the node's that writes its every-period topics to ROS.

Unpaced, the physics thread spent about a seventh of each period publishing
``/clock`` (three subscribers), ``joint_states``, the objects' poses and the arm's
controller state: on these virtual machines a loopback send that wakes a process
on the other core costs 20-30 us, and a message costs as much again in rospy. No
thread of the node can send while the engine steps (pybullet and dartpy hold the
interpreter through their step), so the sends moved to a process of their own: the
physics thread writes each period's numbers into a ring of shared-memory slots
(:class:`Ring`: a few us, no system call), and the relay, on the other core, builds
the messages and publishes every slot in order with the same non-blocking
publishers (ros/publishing.py). Only numbers cross; the names, frames and topics
are fixed when the relay starts (:class:`Channel`).

The relay polls the ring: it sleeps POLL_PERIOD while nothing is new, twice as long
each time up to POLL_LONGEST, then waits on a pipe that the node writes to only
while the relay says it waits there (paced, a period comes only every 10 ms of
wall time: the relay then sleeps on the pipe rather than waking to poll). It never
falls more than MAX_AHEAD periods behind: the node waits for it there (as a
roscpp publisher would block on a full socket), so its subscribers see /clock at
most that far behind the node's own time (the stamps of what the node still
publishes itself: action results and status, Range, diagnostics).

    python -m sake_sim.ros.relay <spec json>   (started by the node, never by hand)
"""
import json
import os
import select
import signal
import struct
import subprocess
import sys
import time
from multiprocessing import shared_memory

from control_msgs.msg import JointTrajectoryControllerState
from geometry_msgs.msg import PoseStamped, TransformStamped
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from tf2_msgs.msg import TFMessage
from trajectory_msgs.msg import JointTrajectoryPoint

from sake_sim.ros import publishing

#: Periods the node may be ahead of the relay before it waits for it. CHOSEN: 2
#: periods (20 ms of sim time; ~2 ms of wall unpaced): enough for the relay to take
#: a period while the node steps the next, little enough that no client sees the
#: world late (a relay 3 periods behind and skipping made the pick and place's
#: clients wait and its episode 30-50 % longer in sim time).
MAX_AHEAD = 2
#: Slots in the ring: more than MAX_AHEAD, so the node never writes a slot still read.
SLOTS = 8
#: The relay's first sleep when it found nothing new, s (then doubled up to
#: POLL_LONGEST, after which it waits on the pipe). CHOSEN: a tenth of a period
#: unpaced at ~10x; ~3 ms of nothing new before it waits on the pipe.
POLL_PERIOD = 0.0001
POLL_LONGEST = 0.002
#: The longest wait on the pipe, s: a wake the node missed (the two sides' flags
#: crossing) costs at most this. CHOSEN: a control period of wall time at real time.
PIPE_WAIT = 0.01
#: How long the node waits for the relay to start and for a lagging relay before it
#: gives up on it, s of wall time. CHOSEN: far above a start (~1 s: rospy's import
#: and registration) and any lag of a live relay.
START_TIMEOUT = 60.0
STALL_TIMEOUT = 30.0
#: The node's sleep while it waits for the relay to catch up, s.
WAIT_PERIOD = 0.0001

#: periods written, periods published, the relay's state, whether it waits on the pipe
_COUNTERS = struct.Struct("<qqqq")
_READY, _CLOSED = 1, 2  # relay state: subscribed and publishing; told to stop


class RelayError(RuntimeError):
    """The relay process is gone or stalled."""


class Channel:
    """One topic the relay publishes: its kind, its topic and its fixed fields.

    * ``clock``: rosgraph_msgs/Clock, no values (the stamp is the slot's);
    * ``joints``: sensor_msgs/JointState of ``names``, the values ``fields`` of them
      ("position", "velocity", "effort", each len(names) doubles);
    * ``pose``: geometry_msgs/PoseStamped in ``frame``: position, quaternion (x, y, z, w);
    * ``controller``: control_msgs/JointTrajectoryControllerState of ``names``:
      desired positions and velocities, then actual ones (errors are the relay's);
    * ``tf``: tf2_msgs/TFMessage, one transform from ``frame`` to each of ``names``:
      position and quaternion (x, y, z, w) of each, in turn.
    """

    KINDS = ("clock", "joints", "pose", "controller", "tf")

    def __init__(self, kind, topic, names=(), fields=("position", "velocity", "effort"),
                 frame=""):
        if kind not in self.KINDS:
            raise ValueError("unknown channel kind %r" % (kind,))
        self.kind, self.topic, self.names, self.fields, self.frame = (
            kind, topic, list(names), list(fields), frame)
        #: The doubles it takes in a slot.
        self.size = {"clock": 0, "joints": len(self.fields) * len(self.names), "pose": 7,
                     "controller": 4 * len(self.names), "tf": 7 * len(self.names)}[kind]

    def spec(self):
        return dict(kind=self.kind, topic=self.topic, names=self.names, fields=self.fields,
                    frame=self.frame)


class Ring:
    """SLOTS slots, each a stamp, one presence flag per channel, then every channel's
    doubles, after the four counters (_COUNTERS). The node writes, the relay reads; neither
    overwrites what the other still uses (MAX_AHEAD < SLOTS)."""

    def __init__(self, channels, name=None):
        self.channels = channels
        self.offsets, at = [], 1 + len(channels)
        for c in channels:
            self.offsets.append(at)
            at += c.size
        self._slot = struct.Struct("<%dd" % at)
        self.owner = name is None
        size = _COUNTERS.size + SLOTS * self._slot.size
        self.shm = shared_memory.SharedMemory(name=name, create=self.owner, size=size)
        if not self.owner:  # the relay's copy: the node owns and unlinks it
            _untrack(self.shm)
        self.name = self.shm.name
        self._values = [0.0] * at

    def counters(self):
        return _COUNTERS.unpack_from(self.shm.buf, 0)

    def _set(self, index, value):
        struct.pack_into("<q", self.shm.buf, 8 * index, value)

    def write(self, k, stamp, present):
        """Slot of period ``k`` (1-based): the stamp and ``present`` {channel index:
        values}; then counts it written."""
        v = self._values
        v[0] = stamp
        for i, (off, c) in enumerate(zip(self.offsets, self.channels)):
            values = present.get(i)
            v[1 + i] = 0.0 if values is None else 1.0
            if values is not None and c.size:
                if len(values) != c.size:
                    raise ValueError("channel %s takes %d values, got %d"
                                     % (c.topic, c.size, len(values)))
                v[off:off + c.size] = values
        self._slot.pack_into(self.shm.buf, _COUNTERS.size + (k % SLOTS) * self._slot.size, *v)
        self._set(0, k)

    def read(self, k):
        """(stamp, {channel index: values}) of period k."""
        v = self._slot.unpack_from(self.shm.buf, _COUNTERS.size + (k % SLOTS) * self._slot.size)
        present = {}
        for i, (off, c) in enumerate(zip(self.offsets, self.channels)):
            if v[1 + i]:
                present[i] = v[off:off + c.size]
        return v[0], present

    def close(self):
        self.shm.close()
        if self.owner:
            self.shm.unlink()


def _untrack(shm):
    """The relay only maps the node's segment: Python's resource tracker must not
    unlink it when the relay exits (it would, for a segment it did not create)."""
    try:
        from multiprocessing import resource_tracker
        resource_tracker.unregister(shm._name, "shared_memory")
    except Exception:  # an older Python without the tracker: nothing to undo
        pass


class Relay:
    """The node's side: starts the relay process, writes each period, closes it."""

    def __init__(self, channels, node_name):
        self.channels = list(channels)
        self.ring = Ring(self.channels)
        self._k = 0
        #: Wall seconds the node has waited for a relay MAX_AHEAD periods behind.
        self.waited = 0.0
        ns, _, base = node_name.rpartition("/")
        self._wake_r, self._wake = os.pipe()
        os.set_blocking(self._wake, False)
        spec = dict(shm=self.ring.name, name=base + "_relay", wake=self._wake_r,
                    channels=[c.spec() for c in self.channels])
        env = dict(os.environ, ROS_NAMESPACE=ns or "/")
        self.process = subprocess.Popen([sys.executable, "-m", "sake_sim.ros.relay",
                                         json.dumps(spec)], env=env, pass_fds=(self._wake_r,))
        deadline = time.monotonic() + START_TIMEOUT
        while self.ring.counters()[2] != _READY:
            if self.process.poll() is not None or time.monotonic() > deadline:
                self.close()
                raise RelayError("the relay process did not start (exit code %s)"
                                 % self.process.returncode)
            time.sleep(0.01)

    def publish(self, stamp, present):
        """Hands period's ``present`` {channel index: values} over, stamped ``stamp``
        (s); waits while the relay is MAX_AHEAD periods behind."""
        ring = self.ring
        if self._k - ring.counters()[1] >= MAX_AHEAD:
            start = time.monotonic()
            deadline = start + STALL_TIMEOUT
            while self._k - ring.counters()[1] >= MAX_AHEAD:
                if self.process.poll() is not None or time.monotonic() > deadline:
                    raise RelayError("the relay process %s" % (
                        "ended (exit code %s)" % self.process.returncode
                        if self.process.returncode is not None else "stalled"))
                time.sleep(WAIT_PERIOD)
            self.waited += time.monotonic() - start
        self._k += 1
        ring.write(self._k, stamp, present)
        if ring.counters()[3]:  # the relay waits on the pipe: wake it
            try:
                os.write(self._wake, b"w")
            except BlockingIOError:  # the pipe is full of wakes already
                pass

    def close(self):
        """Tells the relay to stop once it has published everything, then frees the ring."""
        if self.ring is None:
            return
        self.ring._set(2, _CLOSED)
        try:
            os.write(self._wake, b"w")
        except BlockingIOError:
            pass
        try:
            self.process.wait(timeout=5.0)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()
        self.ring.close()
        self.ring = None
        os.close(self._wake)
        os.close(self._wake_r)


_TYPES = {"clock": Clock, "joints": JointState, "pose": PoseStamped,
          "controller": JointTrajectoryControllerState, "tf": TFMessage}


def _publishers(channels):
    return [publishing.publisher(c.topic, _TYPES[c.kind]) for c in channels]


def _message(c, stamp, v):
    """The message of channel ``c`` at ``stamp`` (rospy.Time) from its values ``v``."""
    if c.kind == "clock":
        return Clock(clock=stamp)
    if c.kind == "joints":
        msg = JointState(name=c.names)
        n = len(c.names)
        for k, field in enumerate(c.fields):
            setattr(msg, field, v[k * n:(k + 1) * n])
    elif c.kind == "pose":
        msg = PoseStamped()
        msg.header.frame_id = c.frame
        p, o = msg.pose.position, msg.pose.orientation
        p.x, p.y, p.z, o.x, o.y, o.z, o.w = v
    elif c.kind == "tf":
        msg = TFMessage()
        for k, child in enumerate(c.names):
            t = TransformStamped()
            t.header.stamp, t.header.frame_id, t.child_frame_id = stamp, c.frame, child
            p, o = t.transform.translation, t.transform.rotation
            p.x, p.y, p.z, o.x, o.y, o.z, o.w = v[7 * k:7 * k + 7]
            msg.transforms.append(t)
        return msg  # (no header of its own)
    else:
        n = len(c.names)
        dq, dv, q, qd = (v[k * n:(k + 1) * n] for k in range(4))
        msg = JointTrajectoryControllerState(joint_names=c.names)
        msg.desired = JointTrajectoryPoint(positions=dq, velocities=dv)
        msg.actual = JointTrajectoryPoint(positions=q, velocities=qd)
        msg.error = JointTrajectoryPoint(positions=[a - b for a, b in zip(dq, q)],
                                         velocities=[a - b for a, b in zip(dv, qd)])
    msg.header.stamp = stamp
    return msg


def main(argv=None):
    spec = json.loads((argv or sys.argv)[1])
    # roslaunch stops a node by SIGINT to its process group, the relay's too: the relay
    # instead publishes what the node wrote and stops when the node closes it, or is gone.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    import rospy
    rospy.init_node(spec["name"], disable_signals=True, disable_rostime=True)
    channels = [Channel(**c) for c in spec["channels"]]
    ring = Ring(channels, name=spec["shm"])
    pubs = _publishers(channels)
    parent, done, nap, wake = os.getppid(), 0, POLL_PERIOD, spec["wake"]
    ring._set(2, _READY)
    try:
        while True:
            written, _, state, _ = ring.counters()
            if written == done:
                if state == _CLOSED or os.getppid() != parent or rospy.is_shutdown():
                    break
                if nap < POLL_LONGEST:
                    time.sleep(nap)
                    nap *= 2
                    continue
                ring._set(3, 1)  # waiting: the node writes to the pipe
                if ring.counters()[0] == done:
                    if select.select([wake], [], [], PIPE_WAIT)[0]:
                        os.read(wake, 4096)
                ring._set(3, 0)
                continue
            nap = POLL_PERIOD
            while done < written:
                stamp, present = ring.read(done + 1)
                t = rospy.Time.from_sec(stamp)
                for i, values in present.items():
                    pub = pubs[i]
                    if pub.get_num_connections():  # no message built for no one
                        pub.publish(_message(channels[i], t, values))
                done += 1
                ring._set(1, done)
    finally:
        ring.close()


if __name__ == "__main__":
    main()
