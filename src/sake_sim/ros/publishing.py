"""Publishers that never wait on a subscriber: the relay's (ros/relay.py) and what the
physics thread still sends itself (Range, ~performance).

rospy offers two kinds. A publisher with a ``queue_size`` hands every message
to a writer thread per subscriber and yields the interpreter to it
(``time.sleep(0)`` in ``QueuedConnection.write_data``): at the node's 100 Hz
topics, unpaced, that hand-over took most of the physics thread's publishing
time. Without a queue (``queue_size=None``) ``publish`` writes on the calling
thread with a blocking ``sendall``: a subscriber that stops reading (a
suspended ``rostopic echo``) then stops the simulation once its socket buffer is
full (measured: /clock froze within seconds).

:func:`publisher` is the second kind with the first kind's promise: each
subscriber's socket is written without blocking. A message the socket cannot
take whole is kept (never split: TCPROS frames messages by length) and sent
before the next one; while such a remainder still waits, newer messages to that
subscriber are dropped, as a full rospy queue drops its oldest. It relies on
rospy 1.16's internals (``_PublisherImpl.add_connection``, the connection's
``socket``), the same ones rospy's own ``QueuedConnection`` proxies.
"""
import errno
import socket
import warnings

import rospy
from rospy.exceptions import TransportTerminated


class _Unblocked:
    """A subscriber's TCPROS connection written with non-blocking sends (a proxy, as
    rospy's QueuedConnection is: rospy finds it again by its file number)."""

    def __init__(self, connection):
        self._connection = connection
        self._pending = b""  # the unsent rest of one message
        self.dropped = 0  # messages dropped because the subscriber did not read

    def __getattr__(self, name):
        if name.startswith("__"):
            raise AttributeError(name)
        return getattr(self._connection, name)

    def _send(self, data):
        try:
            return self._connection.socket.send(data, socket.MSG_DONTWAIT)
        except BlockingIOError:
            return 0
        except OSError as e:
            if e.errno in (errno.EPIPE, errno.ECONNRESET, errno.EBADF):
                self._connection.close()
                raise TransportTerminated(str(e))
            raise

    def write_data(self, data):
        c = self._connection
        if c.done or not c.socket:
            raise TransportTerminated("connection closed")
        if self._pending:
            self._pending = self._pending[self._send(self._pending):]
            if self._pending:
                self.dropped += 1
                return True
        sent = self._send(data)
        if sent < len(data):
            self._pending = data[sent:]
        c.stat_bytes += sent
        c.stat_num_msg += 1
        return True


def publisher(topic, data_class):
    """A rospy Publisher whose every subscriber connection is an _Unblocked one."""
    with warnings.catch_warnings():  # rospy warns about a publisher without a queue
        warnings.simplefilter("ignore", SyntaxWarning)
        pub = rospy.Publisher(topic, data_class, queue_size=None)
    impl = pub.impl
    if not getattr(impl, "_sake_unblocked", False):  # one impl per topic and process
        add = impl.add_connection
        impl.add_connection = lambda c: add(_Unblocked(c))
        impl._sake_unblocked = True
    return pub
