<?xml version="1.0"?>
<package format="2">
  <name>placement_opt</name>
  <version>0.1.0</version>
  <description>The LiDAR placement optimiser: state space, simulation-in-the-loop objective, optimisers and reports.</description>
  <maintainer email="dev@wheelchair.local">wheelchair developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
</package>
