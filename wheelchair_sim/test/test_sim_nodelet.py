#!/usr/bin/python3
"""Checks the running Sim nodelet from outside: clock, scans, odometry, ground
truth, the tf tree, and that cmd_vel moves the chair (and its timeout stops it).
Started by sim_nodelet.test; every wait is in wall-clock seconds."""
import math
import threading
import time
import unittest

import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import LaserScan

PKG = "wheelchair_sim"
WAIT_S = 30.0  # wall seconds for the first message of a topic


def collect(topic, msg_type, count, timeout=WAIT_S):
    """The first `count` messages on `topic` (fails the test on timeout)."""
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


def yaw_of(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


class TestSimNodelet(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_sim_nodelet")
        cls.sensor = rospy.get_param("~sensor", "laser")
        cls.beams = int(rospy.get_param("~beams", 360))
        cls.fov = math.radians(float(rospy.get_param("~fov_deg", 180.0)))
        cls.mount = [float(v) for v in rospy.get_param("~mount", [0.545, 0.0, 0.24])]
        cls.tf_buffer = tf2_ros.Buffer(cache_time=rospy.Duration(30.0))
        cls.tf_listener = tf2_ros.TransformListener(cls.tf_buffer)

    def test_clock_advances(self):
        first = collect("/clock", Clock, 1)[0].clock
        self.assertGreater(first.to_sec(), 999.0, "sim time starts at the 1000 s epoch")
        time.sleep(1.0)
        later = collect("/clock", Clock, 1)[0].clock
        advance = (later - first).to_sec()
        # 10 x real time: about 10 s of sim time per wall second (allow a slow machine).
        self.assertGreater(advance, 2.0)
        self.assertLess(advance, 40.0)
        self.assertGreater(rospy.Time.now().to_sec(), 999.0, "use_sim_time follows /clock")

    def test_scans(self):
        scans = collect("/%s/scan" % self.sensor, LaserScan, 5)
        increment = self.fov / (self.beams - 1)
        for s in scans:
            self.assertEqual(s.header.frame_id, self.sensor + "_link")
            self.assertEqual(len(s.ranges), self.beams)
            self.assertAlmostEqual(s.angle_min, -0.5 * self.fov, places=5)
            self.assertAlmostEqual(s.angle_increment, increment, places=6)
            self.assertAlmostEqual(s.angle_max, 0.5 * self.fov, places=4)
            self.assertLess(s.range_min, s.range_max)
            finite = sum(1 for r in s.ranges if math.isfinite(r))
            self.assertGreater(finite, 0.9 * self.beams, "a small room: nearly every beam returns")
            for r in s.ranges:
                if math.isfinite(r):
                    self.assertGreaterEqual(r, s.range_min - 1e-6)
                    self.assertLessEqual(r, s.range_max + 1e-6)
        stamps = [s.header.stamp.to_sec() for s in scans]
        self.assertEqual(stamps, sorted(stamps))
        self.assertGreater(stamps[-1], stamps[0])

    def test_odom_and_ground_truth(self):
        odom = collect("/odom", Odometry, 3)
        for o in odom:
            self.assertEqual(o.header.frame_id, "odom")
            self.assertEqual(o.child_frame_id, "base_link")
        truth = collect("/ground_truth", Odometry, 3)
        for t in truth:
            self.assertEqual(t.header.frame_id, "map")
            self.assertEqual(t.child_frame_id, "base_link")
            self.assertTrue(-10.0 < t.pose.pose.position.x < 10.0 and -4.0 < t.pose.pose.position.y < 4.0)

    def lookup(self, target, source):
        deadline = time.time() + WAIT_S
        last_error = None
        while time.time() < deadline and not rospy.is_shutdown():
            try:
                return self.tf_buffer.lookup_transform(target, source, rospy.Time(0))
            except (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException) as e:
                last_error = e
            time.sleep(0.1)
        self.fail("no transform %s -> %s: %s" % (target, source, last_error))

    def test_tf_tree(self):
        frame = self.sensor + "_link"
        mount = self.lookup("base_link", frame).transform.translation
        self.assertAlmostEqual(mount.x, self.mount[0], places=6)
        self.assertAlmostEqual(mount.y, self.mount[1], places=6)
        self.assertAlmostEqual(mount.z, self.mount[2], places=6)
        self.lookup("odom", "base_link")
        t = self.lookup("odom", frame)
        self.assertEqual(t.header.frame_id, "odom")
        self.assertEqual(t.child_frame_id, frame)
        # Ground truth is on its own topic, never in tf.
        frames = self.tf_buffer.all_frames_as_string()
        self.assertNotIn("Frame map ", frames)
        self.assertNotIn("parent map", frames)

    def test_cmd_vel_moves_ground_truth(self):
        pub = rospy.Publisher("/cmd_vel", Twist, queue_size=10)
        before = collect("/ground_truth", Odometry, 1)[0].pose.pose
        forward = Twist()
        forward.linear.x = 0.3
        # 1.5 wall s at 10 x: ~15 s of sim time, ~4 m; 50 Hz keeps inside the 0.5 s (sim) timeout.
        end = time.time() + 1.5
        while time.time() < end and not rospy.is_shutdown():
            pub.publish(forward)
            time.sleep(0.02)
        moving = collect("/ground_truth", Odometry, 1)[0]
        after = moving.pose.pose
        yaw = yaw_of(before.orientation)
        dx = after.position.x - before.position.x
        dy = after.position.y - before.position.y
        along = dx * math.cos(yaw) + dy * math.sin(yaw)
        self.assertGreater(along, 0.5, "the chair drove %.3f m forward" % along)
        self.assertGreater(moving.twist.twist.linear.x, 0.1)
        # No more commands: after the timeout the chair stands still.
        time.sleep(0.5)
        a = collect("/ground_truth", Odometry, 1)[0]
        time.sleep(0.3)
        b = collect("/ground_truth", Odometry, 1)[0]
        self.assertLess(abs(b.pose.pose.position.x - a.pose.pose.position.x), 1e-6)
        self.assertEqual(b.twist.twist.linear.x, 0.0)


if __name__ == "__main__":
    rostest.rosrun(PKG, "test_sim_nodelet", TestSimNodelet)
