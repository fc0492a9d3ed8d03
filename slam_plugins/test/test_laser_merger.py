#!/usr/bin/python3
"""Checks the LaserMerger nodelet and both ways of multi-LiDAR SLAM from
outside, while the Sim nodelet drives back_and_forth in the small room with a
front and a back LiDAR: the merged scan (frame, bins, both sensors in it,
ranges that match the room seen from the ground-truth pose), that it keeps
coming when an input never publishes or stops, and SLAM on the merged scan
(/slam) and on both LiDARs natively (/slam_native) against /ground_truth.
Started by laser_merger.test."""
import math
import time
import unittest

import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import OccupancyGrid
from sensor_msgs.msg import LaserScan

import slam_test_support as support

PKG = "slam_plugins"
ROOM_X, ROOM_Y = 10.0, 4.0  # the small room's interior: [-10, 10] x [-4, 4]


def room_range(x, y, heading):
    """Distance from (x, y) along `heading` to the small room's walls."""
    dx, dy = math.cos(heading), math.sin(heading)
    best = float("inf")
    if dx > 1e-9:
        best = min(best, (ROOM_X - x) / dx)
    elif dx < -1e-9:
        best = min(best, (-ROOM_X - x) / dx)
    if dy > 1e-9:
        best = min(best, (ROOM_Y - y) / dy)
    elif dy < -1e-9:
        best = min(best, (-ROOM_Y - y) / dy)
    return best


class TestLaserMerger(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_laser_merger")
        cls.min_driven = float(rospy.get_param("~min_driven", 8.0))
        cls.max_error = float(rospy.get_param("~max_position_error", 0.3))
        cls.max_yaw_error = float(rospy.get_param("~max_yaw_error", 0.1))
        cls.tf_buffer = tf2_ros.Buffer(cache_time=rospy.Duration(60.0))
        cls.tf_listener = tf2_ros.TransformListener(cls.tf_buffer)
        cls.truth = support.GroundTruth()
        cls.merged = support.Recorder("/merged_scan", LaserScan)
        cls.poses = {name: support.Recorder("/%s/pose" % name, PoseStamped) for name in ("slam", "slam_native")}

    def wait_driven(self, metres):
        support.wait_for(lambda: self.truth.distance_driven() >= metres, 120.0,
                         "the chair to drive %.1f m (ground truth)" % metres)

    def test_merged_scan_is_one_virtual_sensor_in_base_link(self):
        self.wait_driven(0.5)  # both LiDARs have spoken by now
        scans = support.collect("/merged_scan", LaserScan, 10)
        for s in scans:
            self.assertEqual(s.header.frame_id, "base_link")
            self.assertAlmostEqual(s.angle_min, -math.pi, places=5)
            self.assertAlmostEqual(s.angle_increment, math.pi / 360.0, places=7)
            self.assertEqual(len(s.ranges), 720)
            self.assertAlmostEqual(s.range_max, 30.0, places=5)
            front = back = 0
            for i, r in enumerate(s.ranges):
                if not math.isfinite(r):
                    continue
                a = s.angle_min + i * s.angle_increment
                self.assertLess(r, 22.0, "no return beyond the room's diagonal")
                if abs(a) < math.radians(80):
                    front += 1
                elif abs(a) > math.radians(100):
                    back += 1
            # Both LiDARs are in every merge (360 beams each over 180 deg).
            self.assertGreater(front, 250)
            self.assertGreater(back, 250)
        stamps = [s.header.stamp.to_sec() for s in scans]
        self.assertEqual(stamps, sorted(stamps))

    def test_merged_ranges_match_the_room_from_the_true_pose(self):
        self.wait_driven(1.0)
        checked = 0
        errors = []
        recent = self.merged.snapshot()[-100:]
        self.truth.wait_until(recent[-1][0])
        for stamp, s in recent:
            g = self.truth.at(stamp, tolerance=0.011)
            if g is None:
                continue
            for deg in (-150, -135, -30, 0, 30, 135, 150, 180):
                i = int(round((math.radians(deg) - s.angle_min) / s.angle_increment)) % len(s.ranges)
                r = s.ranges[i]
                if not math.isfinite(r):
                    continue
                a = s.angle_min + i * s.angle_increment
                errors.append(abs(r - room_range(g[0], g[1], g[2] + a)))
            checked += 1
        self.assertGreater(checked, 5, "merged scans with a ground-truth pose")
        errors.sort()
        median, p90 = errors[len(errors) // 2], errors[int(0.9 * (len(errors) - 1))]
        rospy.loginfo("merged ranges vs the room: %d scans of %d, %d bins, median error %.3f m, 90 %% %.3f m",
                      checked, len(recent), len(errors), median, p90)
        # Range noise 0.03 m, 0.5 deg bins at up to 17 m and motion compensation.
        self.assertLess(median, 0.06)
        self.assertLess(p90, 0.2)

    def test_merged_at_a_fixed_rate(self):
        scans = support.collect("/merged_scan_5hz", LaserScan, 11)
        gaps = sorted(b.header.stamp.to_sec() - a.header.stamp.to_sec() for a, b in zip(scans, scans[1:]))
        median = gaps[len(gaps) // 2]
        self.assertGreater(gaps[0], 0.0, "stamps move forward")
        self.assertGreater(median, 0.15)
        self.assertLess(median, 0.25)
        self.assertEqual(len(scans[-1].ranges), 720)

    def test_no_stall_when_an_input_is_silent_or_stops(self):
        # ghost/scan never publishes; fake/scan publishes for a while, then stops.
        fake = rospy.Publisher("/fake/scan", LaserScan, queue_size=10)
        front = support.collect("/front/scan", LaserScan, 1)[0]
        support.wait_for(lambda: fake.get_num_connections() > 0, 30.0, "the merger to subscribe fake/scan")
        for _ in range(10):
            msg = support.collect("/front/scan", LaserScan, 1)[0]
            msg.ranges = [float("nan")] * len(msg.ranges)  # says nothing: the merge stays the same
            fake.publish(msg)
        fake.unregister()
        time.sleep(0.5)  # > max_age of sim time at 5 x
        before = self.merged.count()
        time.sleep(2.0)
        after = self.merged.count()
        # 2 wall s at 5 x = 10 s of sim time; two 10 Hz inputs: about 200 merges.
        self.assertGreater(after - before, 50, "merged scans keep coming (%d in 2 s)" % (after - before))
        self.assertIsNotNone(front)

    def check_slam(self, name):
        poses = [(s, support.pose_of(m.pose)) for s, m in self.poses[name].snapshot()]
        errors = support.pose_errors(poses, self.truth)
        self.assertGreater(len(errors), 50, "%s poses with ground truth" % name)
        worst = max(e for _, e, _ in errors)
        worst_yaw = max(a for _, _, a in errors)
        rospy.loginfo("%s vs ground truth over %d poses: max %.3f m, %.4f rad, last %.3f m", name, len(errors),
                      worst, worst_yaw, errors[-1][1])
        self.assertLess(worst, self.max_error, name)
        self.assertLess(worst_yaw, self.max_yaw_error, name)

    def check_map(self, topic, name):
        grid = support.collect(topic, OccupancyGrid, 1)[0]
        occupied, free, unknown = support.map_stats(grid)
        # SLAM map -> world, from the first SLAM pose and the ground truth then.
        poses = [(s, support.pose_of(m.pose)) for s, m in self.poses[name].snapshot()]
        self.truth.wait_until(poses[0][0])
        first = next((s, p) for s, p in poses if self.truth.at(s) is not None)
        align = support.compose(self.truth.at(first[0]), support.inverse(first[1]))
        near = support.occupied_near_walls(grid, align=align)
        outside = support.free_outside_room(grid, align)
        rospy.loginfo("%s map: %d occupied, %d free, %d unknown; %.1f %% of the occupied on the walls, "
                      "%.1f %% of the free outside the room", name, occupied, free, unknown, 100 * near, 100 * outside)
        self.assertGreater(occupied, 200, name)
        self.assertGreater(free, 5000, name)
        self.assertGreater(near, 0.9, name)
        # The merger's blind bins are NaN (unseen_bins: nan): no clearing through walls.
        self.assertLess(outside, 0.05, name)

    def test_slam_on_the_merged_scan(self):
        self.wait_driven(self.min_driven)
        support.lookup(self.tf_buffer, "map", "odom")
        self.check_map("/map", "slam")
        self.check_slam("slam")

    def test_slam_on_both_lidars_natively(self):
        self.wait_driven(self.min_driven)
        self.check_map("/slam_native/map", "slam_native")
        self.check_slam("slam_native")


if __name__ == "__main__":
    rostest.rosrun(PKG, "test_laser_merger", TestLaserMerger)
