"""What the Slam / LaserMerger rostest nodes share: waiting for messages and
transforms, planar pose arithmetic, ground truth lookup, map statistics and a
std_srvs/Trigger client. Every wait is in wall-clock seconds."""
import bisect
import math
import os
import threading
import time

import rospy
import tf2_ros
from nav_msgs.msg import Odometry

WAIT_S = 60.0  # wall seconds for the first message of a topic


def collect(topic, msg_type, count, timeout=WAIT_S):
    """The first `count` messages on `topic` (AssertionError on timeout)."""
    got = []
    done = threading.Event()

    def callback(msg):
        if len(got) < count:
            got.append(msg)
        if len(got) >= count:
            done.set()

    sub = rospy.Subscriber(topic, msg_type, callback, queue_size=count + 10)
    try:
        done.wait(timeout)
    finally:
        sub.unregister()
    if len(got) < count:
        raise AssertionError("%d of %d messages on %s within %.0f s" % (len(got), count, topic, timeout))
    return got


def wait_for(predicate, timeout, what):
    """Polls `predicate` every 0.1 s; AssertionError naming `what` on timeout."""
    deadline = time.time() + timeout
    while time.time() < deadline and not rospy.is_shutdown():
        if predicate():
            return
        time.sleep(0.1)
    raise AssertionError("timed out after %.0f s waiting for %s" % (timeout, what))


def yaw_of(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def wrap(a):
    return math.atan2(math.sin(a), math.cos(a))


def compose(a, b):
    """a (+) b for planar poses (x, y, theta)."""
    c, s = math.cos(a[2]), math.sin(a[2])
    return (a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], wrap(a[2] + b[2]))


def inverse(p):
    c, s = math.cos(p[2]), math.sin(p[2])
    return (-c * p[0] - s * p[1], s * p[0] - c * p[1], wrap(-p[2]))


def pose_of(pose_msg):
    return (pose_msg.position.x, pose_msg.position.y, yaw_of(pose_msg.orientation))


class Recorder(object):
    """Keeps every message of a topic as (stamp, message), from now on."""

    def __init__(self, topic, msg_type, stamp_of=lambda m: m.header.stamp.to_sec()):
        self.lock = threading.Lock()
        self.items = []
        self.stamp_of = stamp_of
        self.sub = rospy.Subscriber(topic, msg_type, self._callback, queue_size=1000)

    def _callback(self, msg):
        with self.lock:
            self.items.append((self.stamp_of(msg), msg))

    def snapshot(self):
        with self.lock:
            return list(self.items)

    def count(self):
        with self.lock:
            return len(self.items)


class GroundTruth(Recorder):
    """/ground_truth (map -> base_link, 100 Hz) by stamp."""

    def __init__(self, topic="/ground_truth"):
        self.driven = 0.0
        Recorder.__init__(self, topic, Odometry)

    def _callback(self, msg):
        with self.lock:
            if self.items:
                a, b = self.items[-1][1].pose.pose.position, msg.pose.pose.position
                self.driven += math.hypot(b.x - a.x, b.y - a.y)
            self.items.append((self.stamp_of(msg), msg))

    def at(self, stamp, tolerance=0.02):
        """The pose nearest to `stamp` within `tolerance`, else None."""
        items = self.snapshot()
        stamps = [s for s, _ in items]
        i = bisect.bisect_left(stamps, stamp)
        best = None
        for j in (i - 1, i):
            if 0 <= j < len(items) and abs(stamps[j] - stamp) <= tolerance:
                if best is None or abs(stamps[j] - stamp) < abs(stamps[best] - stamp):
                    best = j
        return None if best is None else pose_of(items[best][1].pose.pose)

    def latest_stamp(self):
        items = self.snapshot()
        return items[-1][0] if items else -1.0

    def wait_until(self, stamp, timeout=20.0):
        """Until a pose at or after `stamp` has come (100 Hz keeps Python busy: it lags)."""
        wait_for(lambda: self.latest_stamp() >= stamp, timeout, "ground truth at %.3f s" % stamp)

    def distance_driven(self):
        with self.lock:
            return self.driven


def pose_errors(poses, truth):
    """SLAM poses [(stamp, (x, y, th))] against ground truth, the map frame
    aligned by the first pair (SLAM's map starts where odometry started, the
    ground truth is in the world): [(stamp, position error m, yaw error rad)]."""
    if poses:
        truth.wait_until(poses[-1][0])
    pairs = [(s, p, truth.at(s)) for s, p in poses]
    pairs = [(s, p, g) for s, p, g in pairs if g is not None]
    if not pairs:
        raise AssertionError("no SLAM pose has a ground-truth pose within 0.02 s")
    _, p0, g0 = pairs[0]
    align = compose(g0, inverse(p0))
    out = []
    for s, p, g in pairs:
        a = compose(align, p)
        out.append((s, math.hypot(a[0] - g[0], a[1] - g[1]), abs(wrap(a[2] - g[2]))))
    return out


def lookup(buffer, target, source, timeout=WAIT_S):
    """The latest transform target <- source (AssertionError on timeout)."""
    deadline = time.time() + timeout
    last_error = None
    while time.time() < deadline and not rospy.is_shutdown():
        try:
            return buffer.lookup_transform(target, source, rospy.Time(0))
        except (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException) as e:
            last_error = e
        time.sleep(0.1)
    raise AssertionError("no transform %s -> %s within %.0f s: %s" % (target, source, timeout, last_error))


def map_stats(grid):
    """(occupied, free, unknown) cell counts of a nav_msgs/OccupancyGrid."""
    occupied = sum(1 for v in grid.data if v >= 65)
    free = sum(1 for v in grid.data if 0 <= v <= 19)
    unknown = sum(1 for v in grid.data if v < 0)
    return occupied, free, unknown


def occupied_near_walls(grid, walls_x=(-10.0, 10.0), walls_y=(-4.0, 4.0), align=(0.0, 0.0, 0.0), slack=0.3):
    """Share of occupied cells (in world coordinates after `align`) within
    `slack` m of the small room's walls."""
    res = grid.info.resolution
    ox, oy = grid.info.origin.position.x, grid.info.origin.position.y
    near = total = 0
    w = grid.info.width
    for i, v in enumerate(grid.data):
        if v < 65:
            continue
        cx, cy = ox + (i % w + 0.5) * res, oy + (i // w + 0.5) * res
        x, y, _ = compose(align, (cx, cy, 0.0))
        total += 1
        if min(abs(x - wx) for wx in walls_x) < slack or min(abs(y - wy) for wy in walls_y) < slack:
            near += 1
    return near / float(total) if total else 0.0


def free_outside_room(grid, align, room_x=10.0, room_y=4.0, slack=0.3):
    """Share of free cells (world coordinates after `align`) outside the small
    room: beams cleared through walls, e.g. blind bins read as +inf."""
    res = grid.info.resolution
    ox, oy = grid.info.origin.position.x, grid.info.origin.position.y
    outside = total = 0
    w = grid.info.width
    for i, v in enumerate(grid.data):
        if not 0 <= v <= 19:
            continue
        x, y, _ = compose(align, (ox + (i % w + 0.5) * res, oy + (i // w + 0.5) * res, 0.0))
        total += 1
        if abs(x) > room_x + slack or abs(y) > room_y + slack:
            outside += 1
    return outside / float(total) if total else 0.0


def trigger_service_class():
    """std_srvs/Trigger for rospy: the generated module when installed
    (python3-std-srvs), else made at run time from the package's Trigger.srv."""
    try:
        from std_srvs.srv import Trigger
        return Trigger
    except ImportError:
        pass
    import genmsg
    import genmsg.msg_loader
    import genpy.dynamic
    import rospkg
    try:
        share = rospkg.RosPack().get_path("std_srvs")
    except rospkg.ResourceNotFound:
        share = "/usr/share/std_srvs"
    path = os.path.join(share, "srv", "Trigger.srv")
    ctx = genmsg.MsgContext.create_default()
    spec = genmsg.msg_loader.load_srv_from_file(ctx, path, "std_srvs/Trigger")
    request = genpy.dynamic.generate_dynamic("std_srvs/TriggerRequest", spec.request.text)
    response = genpy.dynamic.generate_dynamic("std_srvs/TriggerResponse", spec.response.text)

    class Trigger(object):
        _type = "std_srvs/Trigger"
        _md5sum = genmsg.compute_md5(ctx, spec)
        _request_class = request["std_srvs/TriggerRequest"]
        _response_class = response["std_srvs/TriggerResponse"]

    Trigger._request_class._md5sum = Trigger._md5sum
    Trigger._response_class._md5sum = Trigger._md5sum
    return Trigger
