# Top-level CMakeLists.txt of the catkin workspace (what catkin's toplevel.cmake does,
# written out so that the repository root is a plain source space).
cmake_minimum_required(VERSION 3.10)
project(wheelchair_workspace)

set(CATKIN_TOPLEVEL TRUE)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CATKIN_TOPLEVEL_FIND_PACKAGE TRUE)
find_package(catkin REQUIRED NO_POLICY_SCOPE)
unset(CATKIN_TOPLEVEL_FIND_PACKAGE)

catkin_workspace()
