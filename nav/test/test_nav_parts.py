#!/usr/bin/python3
"""Checks the navigation parts as separate nodelets (nav_parts.test), from
outside, while the simulator runs the small room at 4 x real time:
the Costmap nodelet's /costmap has the walls, inflated, and the free floor;
the GlobalPlanner's ~make_plan plans from the chair to a free goal and gives
an empty plan with a reason for a goal in a wall; a ~goal makes a /plan that
the Controller follows until the simulator's ground truth is at the goal; an
empty plan stops the chair at once; so does a costmap that stops coming (the
test relays it to the controller).
The small room is 20 x 8 m round the world's origin; the map frame starts at
the chair's start pose (-6, 0, 0) in the world."""
import math
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import PoseStamped, Twist
from nav_msgs.msg import OccupancyGrid, Odometry, Path
from nav_msgs.srv import GetPlan
from std_msgs.msg import String

START_X = -6.0  # the map frame's origin in the world


class Latest:
    """The newest message of a topic, and every status text seen."""

    def __init__(self, topic, msg_type):
        self.lock = threading.Lock()
        self.msg = None
        self.history = []
        self.sub = rospy.Subscriber(topic, msg_type, self._on, queue_size=50)

    def _on(self, msg):
        with self.lock:
            self.msg = msg
            if hasattr(msg, "data"):
                self.history.append(msg.data)

    def get(self):
        with self.lock:
            return self.msg


def wait_for(predicate, timeout, what):
    deadline = time.time() + timeout
    while time.time() < deadline and not rospy.is_shutdown():
        value = predicate()
        if value:
            return value
        time.sleep(0.05)
    raise AssertionError("timed out after %.0f s (wall) waiting for %s" % (timeout, what))


def pose_stamped(x, y, frame="map"):
    p = PoseStamped()
    p.header.frame_id = frame
    p.pose.position.x = x
    p.pose.position.y = y
    p.pose.orientation.w = 1.0
    return p


def cell_value(grid, x, y):
    info = grid.info
    cx = int(math.floor((x - info.origin.position.x) / info.resolution))
    cy = int(math.floor((y - info.origin.position.y) / info.resolution))
    if not (0 <= cx < info.width and 0 <= cy < info.height):
        return None
    return grid.data[cy * info.width + cx]


class TestNavParts(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_nav_parts")
        cls.costmap = Latest("/costmap", OccupancyGrid)
        cls.plan = Latest("/plan", Path)
        cls.cmd = Latest("/cmd_vel", Twist)
        cls.truth = Latest("/ground_truth", Odometry)
        cls.planner_status = Latest("/global_planner/status", String)
        cls.controller_status = Latest("/controller/status", String)
        cls.goal_pub = rospy.Publisher("/global_planner/goal", PoseStamped, queue_size=1, latch=True)
        cls.relay_on = threading.Event()
        cls.relay_on.set()
        cls.relay_pub = rospy.Publisher("/costmap_relay", OccupancyGrid, queue_size=1)
        cls.relay_sub = rospy.Subscriber(
            "/costmap", OccupancyGrid, lambda m: cls.relay_pub.publish(m) if cls.relay_on.is_set() else None,
            queue_size=1)
        cls.plan_pub = rospy.Publisher("/plan", Path, queue_size=1)
        rospy.wait_for_service("/global_planner/make_plan", timeout=60.0)
        cls.make_plan = rospy.ServiceProxy("/global_planner/make_plan", GetPlan)

        def walls_floor_and_chair():
            # The Costmap nodelet grows the map round the chair once tf has its pose.
            g = cls.costmap.get()
            return (g is not None and g.data.count(100) > 200 and g.data.count(0) > 2000
                    and cell_value(g, 0.0, 0.0) is not None)
        wait_for(walls_floor_and_chair, 120.0, "a /costmap with walls, free floor and the chair's start")
        time.sleep(0.5)  # the planner and the controller have it too

    def test_1_costmap_has_walls_inflation_and_floor(self):
        g = self.costmap.get()
        self.assertEqual(g.header.frame_id, "map")
        values = set(g.data)
        self.assertIn(100, values)  # lethal
        self.assertIn(99, values)   # inscribed
        self.assertTrue(any(0 < v < 99 for v in values), "no inflated cost in the costmap")
        # The chair's start is free floor; the east wall (world x = 10) is lethal where mapped.
        self.assertLess(cell_value(g, 0.0, 0.0), 99)

    def test_2_make_plan_to_a_free_goal_and_into_a_wall(self):
        start = PoseStamped()  # no frame: from the chair's pose on tf
        answer = self.make_plan(start=start, goal=pose_stamped(3.0, 0.5), tolerance=0.0)
        poses = answer.plan.poses
        self.assertGreater(len(poses), 10, "no plan to a free goal: %s" % self.planner_status.history)
        self.assertEqual(answer.plan.header.frame_id, "map")
        end = poses[-1].pose.position
        self.assertAlmostEqual(end.x, 3.0, delta=0.05)
        self.assertAlmostEqual(end.y, 0.5, delta=0.05)
        g = self.costmap.get()
        for p in poses:
            v = cell_value(g, p.pose.position.x, p.pose.position.y)
            self.assertIsNotNone(v)
            self.assertLess(v, 99, "the plan's centre line crosses an obstacle at (%.2f, %.2f)"
                            % (p.pose.position.x, p.pose.position.y))
        wall = self.make_plan(start=start, goal=pose_stamped(16.05, 0.0), tolerance=0.0)
        self.assertEqual(len(wall.plan.poses), 0)
        status = wait_for(lambda: self.planner_status.get() if self.planner_status.get().data.startswith("failed: ")
                          else None, 5.0, "~status to say why (statuses: %s)" % self.planner_status.history)
        self.assertGreater(len(status.data), len("failed: "), status.data)
        other_frame = self.make_plan(start=start, goal=pose_stamped(3.0, 0.5, frame="odom"), tolerance=0.0)
        self.assertEqual(len(other_frame.plan.poses), 0)

    def test_3_controller_follows_a_goal_to_the_end(self):
        self.goal_pub.publish(pose_stamped(3.0, 0.5))
        wait_for(lambda: self.plan.get() is not None and len(self.plan.get().poses) > 0, 30.0, "a /plan")
        t0 = rospy.get_time()
        wait_for(lambda: self.controller_status.get() is not None
                 and self.controller_status.get().data == "goal reached", 150.0,
                 "the controller to reach the goal (statuses: %s)" % self.controller_status.history)
        rospy.loginfo("goal reached after %.1f sim-s", rospy.get_time() - t0)
        truth = self.truth.get().pose.pose.position
        self.assertAlmostEqual(truth.x, START_X + 3.0, delta=0.5)
        self.assertAlmostEqual(truth.y, 0.5, delta=0.5)
        cmd = self.cmd.get()
        self.assertEqual((cmd.linear.x, cmd.angular.z), (0.0, 0.0))

    def test_4_an_empty_plan_stops_the_chair(self):
        self.goal_pub.publish(pose_stamped(7.0, -1.0))
        wait_for(lambda: self.cmd.get() is not None and abs(self.cmd.get().linear.x) + abs(self.cmd.get().angular.z) > 0.01,
                 30.0, "the chair to move towards the new goal")
        empty = Path()
        empty.header.frame_id = "map"
        self.plan_pub.publish(empty)
        wait_for(lambda: self.controller_status.get().data == "stopped: empty plan", 10.0,
                 "the controller to stop (statuses: %s)" % self.controller_status.history)
        time.sleep(0.3)
        cmd = self.cmd.get()
        self.assertEqual((cmd.linear.x, cmd.angular.z), (0.0, 0.0))

    def test_5_a_stale_costmap_stops_the_chair(self):
        self.goal_pub.publish(pose_stamped(3.0, -1.0))
        wait_for(lambda: self.cmd.get() is not None and abs(self.cmd.get().linear.x) + abs(self.cmd.get().angular.z) > 0.01,
                 30.0, "the chair to move towards the new goal")
        self.relay_on.clear()
        try:
            wait_for(lambda: self.controller_status.get().data == "stopped: costmap is stale", 20.0,
                     "the controller to stop (statuses: %s)" % self.controller_status.history)
            time.sleep(0.3)
            cmd = self.cmd.get()
            self.assertEqual((cmd.linear.x, cmd.angular.z), (0.0, 0.0))
        finally:
            self.relay_on.set()
        # The costmap back: it goes on.
        wait_for(lambda: self.controller_status.get().data in ("following", "rotating to the goal", "goal reached"),
                 20.0, "the controller to go on (statuses: %s)" % self.controller_status.history)


if __name__ == "__main__":
    rostest.rosrun("wheelchair_nav", "nav_parts", TestNavParts)
