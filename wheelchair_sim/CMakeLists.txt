cmake_minimum_required(VERSION 3.10)
project(wheelchair_sim)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

set(ROS_COMPONENTS roscpp nodelet pluginlib rosbag roslib sensor_msgs nav_msgs geometry_msgs
  rosgraph_msgs tf2_ros tf2_msgs)
find_package(catkin REQUIRED COMPONENTS wheelchair_hw ${ROS_COMPONENTS})
find_package(octomap REQUIRED)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)

# Worlds generated at build time (small room, radish logs) land here.
set(WORLDS_OUTPUT_DIR ${CATKIN_DEVEL_PREFIX}/share/${PROJECT_NAME}/worlds)
file(MAKE_DIRECTORY ${WORLDS_OUTPUT_DIR})
# The shared datasets beside the repository (see ../shared/datasets/README.md).
get_filename_component(DATASETS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../../shared/datasets ABSOLUTE)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES wheelchair_sim_core
  CATKIN_DEPENDS wheelchair_hw ${ROS_COMPONENTS}
)

# The core sees only wheelchair_hw, OctoMap, libpng and zlib: no ROS headers.
include_directories(include ${wheelchair_hw_INCLUDE_DIRS} ${OCTOMAP_INCLUDE_DIRS})

# ROS-free core: every src/*.cpp except the ROS skin (src/ros/) and tool mains.
file(GLOB CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(wheelchair_sim_core ${CORE_SOURCES})
target_link_libraries(wheelchair_sim_core ${wheelchair_hw_LIBRARIES} ${OCTOMAP_LIBRARIES} PNG::PNG ZLIB::ZLIB)
target_compile_definitions(wheelchair_sim_core PRIVATE WHEELCHAIR_WORLDS_DIR="${WORLDS_OUTPUT_DIR}")

install(TARGETS wheelchair_sim_core
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_sim_core
    test/test_map_file.cpp
    test/test_obstacle_grid.cpp
    test/test_ray_caster.cpp)
  target_link_libraries(test_sim_core wheelchair_sim_core gtest_main)
  target_compile_definitions(test_sim_core PRIVATE WORLDS_DIR="${WORLDS_OUTPUT_DIR}")
endif()

# --- worlds from the radish corrected logs (block owned by the world builder) ---

# --- 3D worlds and the small room (block owned by the OctoMap world) ---

# --- ROS skin: Sim nodelet, run_circuit, rostest (block owned by the ROS side) ---
