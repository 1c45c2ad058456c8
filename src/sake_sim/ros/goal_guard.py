"""Workarounds on actionlib's ActionServer for what clients send: each names the
upstream behaviour it fixes (GoalGuard)."""
import rospy

#: A goal stamped further than this ahead of sim time is re-stamped, s. CHOSEN: far
#: above a client's clock skew on one machine; a wall-clock stamp is ~1.7e9 s ahead.
FUTURE_STAMP_TOLERANCE = 1.0


class GoalGuard:
    """Hooks on an actionlib ActionServer (a SimpleActionServer's lower half, or the arm's).

    * A goal stamped in the future (a client on wall time while the node runs on
      /use_sim_time) is re-stamped with the current sim time before the
      SimpleActionServer orders goals by stamp: left as it is, every later goal
      with a sim-time stamp was older and got RECALLED until sim time caught up.
      Warned once per client.
    * A cancel stamped in the future is re-stamped the same way: actionlib keeps the
      newest cancel stamp it has seen (``last_cancel``) and recalls every goal stamped
      before it, so one such cancel shut out every later goal until sim time caught
      up (years, for a wall-clock stamp). Re-stamped, it cancels what was sent before
      it, as actionlib means a stamped cancel to.
    * A cancel of an unknown goal id leaves a goal-less placeholder in the server's
      status list; every later cancel-all walked it and made actionlib log "Attempt
      to get a goal id on an uninitialized ServerGoalHandle" (its debug line reads
      the id before checking the handle). Placeholders are already RECALLING, so
      later cancels skip them.
    """

    def __init__(self, action_server, base):
        self.base = base
        self.action_server = a = action_server
        self.warned = set()
        self._goal_cb, self._cancel_cb = a.internal_goal_callback, a.internal_cancel_callback
        # ActionServer.initialize() subscribes with these attributes at start()
        a.internal_goal_callback = self.on_goal
        a.internal_cancel_callback = self.on_cancel

    def _restamp(self, goal_id, message, kind):
        """Re-stamps ``goal_id`` (of ``message``, a goal or a cancel) with the sim time if
        it is stamped ahead of it; warns once per client and kind."""
        now = rospy.Time.now()
        stamp = goal_id.stamp
        if stamp.to_sec() <= now.to_sec() + FUTURE_STAMP_TOLERANCE:
            return
        caller = getattr(message, "_connection_header", {}).get("callerid", "unknown")
        if (caller, kind) not in self.warned:
            self.warned.add((caller, kind))
            rospy.logwarn("%s: %s from %s stamped %.1f s, %.1f s ahead of sim time: is it "
                          "using /use_sim_time? Its %ss are re-stamped with the sim time on "
                          "arrival (warned once per client)", self.base, kind, caller,
                          stamp.to_sec(), stamp.to_sec() - now.to_sec(), kind)
        goal_id.stamp = now

    def on_goal(self, goal):
        self._restamp(goal.goal_id, goal, "goal")
        self._goal_cb(goal)

    def on_cancel(self, goal_id):
        self._restamp(goal_id, goal_id, "cancel")
        a = self.action_server
        with a.lock:
            placeholders = [st for st in a.status_list if st.goal is None]
            if not placeholders:
                return self._cancel_cb(goal_id)
            known = {st.status.goal_id.id for st in placeholders}
            a.status_list[:] = [st for st in a.status_list if st.goal is not None]
            try:
                self._cancel_cb(goal_id)
            finally:
                added = [st for st in a.status_list
                         if st.goal is None and st.status.goal_id.id in known]
                a.status_list[:] = [st for st in a.status_list if st not in added] + placeholders
