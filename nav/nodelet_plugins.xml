<library path="lib/libwheelchair_nav_nodelets">
  <class name="wheelchair_nav/MoveBase" type="wheelchair_nav::MoveBaseNodelet" base_class_type="nodelet::Nodelet">
    <description>
      Navigation as move_base offers it (move_base_simple/goal and the MoveBase action) on
      the SLAM map, the live scans and tf: costmap, OMPL or grid planner, regulated pure
      pursuit, recovery, abort with a reason.
    </description>
  </class>
  <class name="wheelchair_nav/Explore" type="wheelchair_nav::ExploreNodelet" base_class_type="nodelet::Nodelet">
    <description>
      Frontier exploration as explore_lite does it: frontiers of the SLAM map, goals sent to
      the move_base action, blacklisting after a failed goal or no progress, until no frontier
      is left or a time limit.
    </description>
  </class>
  <class name="wheelchair_nav/Costmap" type="wheelchair_nav::CostmapNodelet" base_class_type="nodelet::Nodelet">
    <description>
      The costmap as a part of its own: the SLAM map inflated for the chair's footprint, the
      live scans marked and cleared, published as nav_msgs/OccupancyGrid on costmap.
    </description>
  </class>
  <class name="wheelchair_nav/GlobalPlanner" type="wheelchair_nav::GlobalPlannerNodelet" base_class_type="nodelet::Nodelet">
    <description>
      The global planner as a part of its own: OMPL (RRT*, Informed RRT*, PRM* on SE(2),
      Reeds-Shepp or Dubins) or the grid planner on the Costmap nodelet's costmap; the
      nav_msgs/GetPlan service ~make_plan and ~goal to plan.
    </description>
  </class>
  <class name="wheelchair_nav/Controller" type="wheelchair_nav::ControllerNodelet" base_class_type="nodelet::Nodelet">
    <description>
      The local controller as a part of its own: regulated pure pursuit along plan to cmd_vel,
      stopping at the goal, before obstacles in the live costmap and on a stale pose.
    </description>
  </class>
</library>
