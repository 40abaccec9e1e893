"""Start-up and shut-down of a lockstep scenario: wait until every observer and the vehicle
stack have subscribed, then load the MujocoWorld nodelet (so no second of the run is missed at
many times real time), run until a sim time, and unload the world again."""
import signal
import subprocess
import time

import rosgraph
import rospy


def wait_until_subscribed(node, topic, timeout=120.0):
    """Blocks until `node` has subscribed `topic` at the master (RuntimeError on timeout)."""
    master = rosgraph.Master(rospy.get_name())
    deadline = time.monotonic() + timeout
    while not rospy.is_shutdown():
        _, subscribers, _ = master.getSystemState()
        if any(t == topic and node in nodes for t, nodes in subscribers):
            return
        if time.monotonic() > deadline:
            raise RuntimeError("%s did not subscribe %s within %.0f s" % (node, topic, timeout))
        time.sleep(0.1)


def wait_for_vehicle_stack(mav, topics, recorder=None, recorder_topic=None, timeout=120.0):
    """Waits for the recorder (if any) and for the vehicle manager `/<mav>/<mav>_manager` to
    subscribe each of `topics` (relative to the vehicle namespace)."""
    if recorder:
        wait_until_subscribed(recorder, recorder_topic, timeout)
    manager = "/%s/%s_manager" % (mav, mav)
    for topic in topics:
        wait_until_subscribed(manager, "/%s/%s" % (mav, topic), timeout)


def start_world(manager, name):
    """Loads the MujocoWorld nodelet `name` (private parameters set by the launch file)."""
    return subprocess.Popen(["/usr/lib/nodelet/nodelet", "load",
                             "passive_force_control/MujocoWorld", manager, "__name:=" + name])


def stop_world(process):
    """Unloads the world (the loader unloads its nodelet on SIGINT)."""
    if process.poll() is None:
        process.send_signal(signal.SIGINT)
        try:
            process.wait(timeout=10.0)
        except subprocess.TimeoutExpired:
            process.kill()


def run_until(end_time, world, tag, on_tick=None, log_period=10.0):
    """Sleeps (wall) until sim time reaches end_time; on_tick(now) is called every loop.
    Raises RuntimeError if the world loader dies. Returns False on ROS shutdown."""
    last_log = -1e9
    while not rospy.is_shutdown():
        now = rospy.Time.now().to_sec()
        if now >= end_time:
            return True
        if now - last_log > log_period:
            rospy.loginfo("%s: sim time %.1f / %.1f s", tag, now, end_time)
            last_log = now
        if world is not None and world.poll() is not None:
            raise RuntimeError("the world nodelet loader exited (code %s)" % world.returncode)
        if on_tick is not None:
            on_tick(now)
        time.sleep(0.005)
    return False


def wait_until_connected(node, topic, timeout=120.0):
    """Blocks until `node` (e.g. a rosbag recorder) has a live inbound connection on `topic`
    (its XML-RPC getBusInfo), i.e. it really receives the topic, not just subscribed at the
    master. At many times real time the difference is seconds of sim time."""
    import xmlrpc.client

    master = rosgraph.Master(rospy.get_name())
    deadline = time.monotonic() + timeout
    while not rospy.is_shutdown():
        try:
            api = master.lookupNode(node)
            code, _, info = xmlrpc.client.ServerProxy(api).getBusInfo(rospy.get_name())
            if code == 1 and any(len(c) >= 6 and c[4] == topic and c[2] == "i" and c[5]
                                 for c in info):
                return
        except Exception:  # node not registered yet, or busy: retry
            pass
        if time.monotonic() > deadline:
            raise RuntimeError("%s has no connection on %s within %.0f s" % (node, topic, timeout))
        time.sleep(0.05)


def wait_for_publisher_connections(publisher, count=1, timeout=60.0):
    """Blocks until a rospy publisher has `count` subscribers connected."""
    deadline = time.monotonic() + timeout
    while not rospy.is_shutdown() and publisher.get_num_connections() < count:
        if time.monotonic() > deadline:
            raise RuntimeError("nobody connected to %s within %.0f s" % (publisher.name, timeout))
        time.sleep(0.02)


def wait_for(predicate, timeout, world, what):
    """Polls predicate() until true; RuntimeError after `timeout` s of sim time or if the
    world loader exits."""
    deadline = rospy.Time.now().to_sec() + timeout
    while not rospy.is_shutdown() and not predicate():
        if rospy.Time.now().to_sec() > deadline:
            raise RuntimeError("%s did not happen within %.1f s (sim)" % (what, timeout))
        if world is not None and world.poll() is not None:
            raise RuntimeError("the world nodelet loader exited (code %s)" % world.returncode)
        time.sleep(0.002)
