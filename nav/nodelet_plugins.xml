<library path="lib/libwheelchair_nav_nodelets">
  <class name="wheelchair_nav/MoveBase" type="wheelchair_nav::MoveBaseNodelet" base_class_type="nodelet::Nodelet">
    <description>
      Navigation as move_base offers it (move_base_simple/goal and the MoveBase action) on
      the SLAM map, the live scans and tf: costmap, OMPL or grid planner, regulated pure
      pursuit, recovery; with ~explore, frontier exploration until no frontier is left.
    </description>
  </class>
</library>
