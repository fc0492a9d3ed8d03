#!/usr/bin/python3
"""Checks the Slam nodelet from outside while the Sim nodelet drives the
back_and_forth circuit in the small room (same manager, sim time at 5 x):
map -> odom in tf, /map with occupied and free cells where the walls are,
/slam/pose against /ground_truth, /slam/path, /slam/save_map, ~initial_map,
and that nodelets with bad parameters or a truncated map file report FATAL
without taking the manager down.
Started by slam_nodelet.test."""
import math
import os
import threading
import unittest

import rospy
import rostest
import tf2_ros
import yaml
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import OccupancyGrid, Path
from rosgraph_msgs.msg import Log

import slam_test_support as support

PKG = "slam_plugins"


class TestSlamNodelet(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_slam_nodelet")
        cls.slam = rospy.get_param("~slam", "/slam")
        cls.map_file = rospy.get_param("~map_file")
        cls.min_driven = float(rospy.get_param("~min_driven", 8.0))
        cls.max_error = float(rospy.get_param("~max_position_error", 0.3))
        cls.max_yaw_error = float(rospy.get_param("~max_yaw_error", 0.1))
        cls.bad_nodelet = rospy.get_param("~bad_nodelet", "/slam_bad")
        cls.tf_buffer = tf2_ros.Buffer(cache_time=rospy.Duration(60.0))
        cls.tf_listener = tf2_ros.TransformListener(cls.tf_buffer)
        cls.truth = support.GroundTruth()
        cls.poses = support.Recorder(cls.slam + "/pose", PoseStamped)
        cls.fatal = []
        cls.fatal_lock = threading.Lock()
        cls.rosout = rospy.Subscriber("/rosout", Log, cls.on_log, queue_size=1000)

    @classmethod
    def on_log(cls, msg):
        if msg.level == Log.FATAL:
            with cls.fatal_lock:
                cls.fatal.append(msg.msg)

    def wait_driven(self, metres):
        support.wait_for(lambda: self.truth.distance_driven() >= metres, 120.0,
                         "the chair to drive %.1f m (ground truth)" % metres)

    def slam_poses(self):
        return [(s, support.pose_of(m.pose)) for s, m in self.poses.snapshot()]

    def alignment(self):
        """SLAM map -> world, from the first SLAM pose and the ground truth then."""
        for s, p in self.slam_poses():
            g = self.truth.at(s)
            if g is not None:
                return support.compose(g, support.inverse(p))
        self.fail("no SLAM pose with ground truth")

    def test_map_to_odom_is_in_tf_and_future_dated(self):
        t = support.lookup(self.tf_buffer, "map", "odom")
        self.assertEqual(t.header.frame_id, "map")
        self.assertEqual(t.child_frame_id, "odom")
        self.assertGreater(t.header.stamp.to_sec(), 1000.0)
        support.lookup(self.tf_buffer, "map", "base_link")
        # Stamped at the scan stamp + transform_tolerance (0.1 s): ahead of the latest pose.
        pose = support.collect(self.slam + "/pose", PoseStamped, 1)[0]
        latest = support.lookup(self.tf_buffer, "map", "odom")
        self.assertGreater(latest.header.stamp.to_sec(), pose.header.stamp.to_sec() - 0.2)
        self.assertEqual(pose.header.frame_id, "map")

    def test_map_has_walls_and_free_space(self):
        self.wait_driven(4.0)
        grid = support.collect("/map", OccupancyGrid, 1)[0]  # latched: the latest
        self.assertEqual(grid.header.frame_id, "map")
        self.assertAlmostEqual(grid.info.resolution, 0.05, places=5)
        self.assertEqual(len(grid.data), grid.info.width * grid.info.height)
        occupied, free, unknown = support.map_stats(grid)
        rospy.loginfo("map %d x %d: %d occupied, %d free, %d unknown", grid.info.width, grid.info.height,
                      occupied, free, unknown)
        self.assertGreater(occupied, 200, "walls in the map")
        self.assertGreater(free, 5000, "free space in the map")
        align = self.alignment()
        near = support.occupied_near_walls(grid, align=align)
        self.assertGreater(near, 0.9, "%.0f %% of the occupied cells lie on the room's walls" % (100 * near))
        outside = support.free_outside_room(grid, align)
        self.assertLess(outside, 0.05, "%.0f %% of the free cells lie outside the room" % (100 * outside))

    def test_pose_follows_ground_truth(self):
        self.wait_driven(self.min_driven)
        errors = support.pose_errors(self.slam_poses(), self.truth)
        self.assertGreater(len(errors), 50, "SLAM poses with ground truth")
        worst = max(e for _, e, _ in errors)
        worst_yaw = max(a for _, _, a in errors)
        rospy.loginfo("SLAM pose vs ground truth over %d poses: max %.3f m, %.4f rad, last %.3f m",
                      len(errors), worst, worst_yaw, errors[-1][1])
        self.assertLess(worst, self.max_error)
        self.assertLess(worst_yaw, self.max_yaw_error)
        # The SLAM pose went where the chair went.
        stamps = [s for s, _ in self.slam_poses()]
        self.assertEqual(stamps, sorted(stamps))

    def test_initial_map_is_published(self):
        grid = support.collect("/slam_initial/map", OccupancyGrid, 1)[0]
        self.assertEqual(grid.header.frame_id, "map")
        self.assertEqual((grid.info.width, grid.info.height), (8, 6))
        self.assertAlmostEqual(grid.info.resolution, 0.25, places=6)
        self.assertAlmostEqual(grid.info.origin.position.x, -1.0, places=6)
        occupied, free, unknown = support.map_stats(grid)
        self.assertEqual((occupied, free, unknown), (24, 24, 0))
        self.assertEqual(grid.data[0], 100)  # row 0 is the lowest y: a wall
        self.assertEqual(grid.data[8 + 1], 0)

    def test_path_is_the_trajectory_in_map(self):
        self.wait_driven(3.0)
        path = support.collect(self.slam + "/path", Path, 1)[0]
        self.assertEqual(path.header.frame_id, "map")
        self.assertGreater(len(path.poses), 10)
        stamps = [p.header.stamp.to_sec() for p in path.poses]
        self.assertEqual(stamps, sorted(stamps))
        first, last = path.poses[0].pose.position, path.poses[-1].pose.position
        self.assertGreater(math.hypot(last.x - first.x, last.y - first.y), 1.0, "the path goes somewhere")

    def test_save_map_writes_map_server_and_native_files(self):
        self.wait_driven(2.0)
        service = self.slam + "/save_map"
        rospy.wait_for_service(service, timeout=support.WAIT_S)
        trigger = rospy.ServiceProxy(service, support.trigger_service_class())
        response = trigger()
        self.assertTrue(response.success, response.message)
        base = self.map_file
        try:
            for ext in (".yaml", ".pgm", ".wcmap"):
                self.assertTrue(os.path.isfile(base + ext), base + ext + " written; " + response.message)
            with open(base + ".yaml") as f:
                meta = yaml.safe_load(f)
            self.assertAlmostEqual(float(meta["resolution"]), 0.05, places=6)
            self.assertEqual(meta["image"], os.path.basename(base) + ".pgm")
            with open(base + ".pgm", "rb") as f:
                self.assertEqual(f.read(2), b"P5")
            with open(base + ".wcmap", "rb") as f:
                head = f.read(12)
            self.assertEqual(head[:8], b"WCSLMAP\0")
            self.assertEqual(int.from_bytes(head[8:12], "little"), 1)
        finally:
            for ext in (".yaml", ".pgm", ".wcmap"):
                if os.path.exists(base + ext):
                    os.remove(base + ext)

    def fatal_reported(self, *parts):
        def reported():
            with self.fatal_lock:
                return any(all(p in m for p in parts) for m in self.fatal)
        support.wait_for(reported, 60.0, "a FATAL message with %s" % ", ".join(parts))

    def test_bad_parameters_are_fatal_not_a_crash(self):
        self.fatal_reported("Slam: ", self.bad_nodelet, "max_range", "must be above min_range")
        self.fatal_reported("Slam: ~initial_map", "truncated.wcmap", "byte 10", "truncated")
        # The manager (and the good Slam in it) lives on.
        before = self.poses.count()
        support.wait_for(lambda: self.poses.count() > before + 5, 30.0, "more SLAM poses after the FATAL")


if __name__ == "__main__":
    rostest.rosrun(PKG, "test_slam_nodelet", TestSlamNodelet)
