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
</library>
