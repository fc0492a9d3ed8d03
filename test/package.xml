<?xml version="1.0"?>
<package format="2">
  <name>wheelchair_tests</name>
  <version>0.1.0</version>
  <description>Integration tests of the whole stack under rostest.</description>
  <maintainer email="dev@wheelchair.local">wheelchair developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
</package>
