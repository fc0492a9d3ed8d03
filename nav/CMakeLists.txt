cmake_minimum_required(VERSION 3.10)
project(wheelchair_nav)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

# The core sees only wheelchair_hw; wheelchair_sim is for the tests and tools
# that drive the simulated chair. The ROS skin adds its components below.
set(ROS_COMPONENTS roscpp nodelet pluginlib tf2_ros actionlib move_base_msgs nav_msgs geometry_msgs sensor_msgs
  std_msgs)
find_package(catkin REQUIRED COMPONENTS wheelchair_hw wheelchair_sim slam_plugins ${ROS_COMPONENTS})

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES wheelchair_nav_core wheelchair_nav_ompl wheelchair_nav_exploration
  CATKIN_DEPENDS wheelchair_hw ${ROS_COMPONENTS}
)

# --- core (ROS-free: costmap, grid planner, frontier search) ---
include_directories(include ${wheelchair_hw_INCLUDE_DIRS})
file(GLOB NAV_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(wheelchair_nav_core ${NAV_CORE_SOURCES})
target_link_libraries(wheelchair_nav_core ${wheelchair_hw_LIBRARIES})

add_executable(nav_core_bench tools/nav_core_bench_main.cpp)
target_link_libraries(nav_core_bench wheelchair_nav_core)

install(TARGETS wheelchair_nav_core nav_core_bench
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_costmap test/test_costmap.cpp)
  target_link_libraries(test_costmap wheelchair_nav_core gtest_main)
  catkin_add_gtest(test_grid_planner test/test_grid_planner.cpp)
  target_link_libraries(test_grid_planner wheelchair_nav_core gtest_main)
  catkin_add_gtest(test_map_padding test/test_map_padding.cpp)
  target_link_libraries(test_map_padding wheelchair_nav_core gtest_main)
  catkin_add_gtest(test_frontier_search test/test_frontier_search.cpp)
  target_link_libraries(test_frontier_search wheelchair_nav_core gtest_main)
  # The controller drives the simulated chair (wheelchair_sim's lockstep core).
  catkin_add_gtest(test_pure_pursuit_controller test/test_pure_pursuit_controller.cpp)
  target_include_directories(test_pure_pursuit_controller PRIVATE ${wheelchair_sim_INCLUDE_DIRS})
  target_link_libraries(test_pure_pursuit_controller wheelchair_nav_core wheelchair_sim_core gtest_main)
  catkin_add_gtest(test_dubins_curve test/test_dubins_curve.cpp)
  target_link_libraries(test_dubins_curve wheelchair_nav_core gtest_main)
  catkin_add_gtest(test_drivable_path test/test_drivable_path.cpp)
  target_link_libraries(test_drivable_path wheelchair_nav_core gtest_main)
  catkin_add_gtest(test_lattice_planner test/test_lattice_planner.cpp)
  target_include_directories(test_lattice_planner PRIVATE ${wheelchair_sim_INCLUDE_DIRS})
  target_link_libraries(test_lattice_planner wheelchair_nav_core wheelchair_sim_core gtest_main)
endif()
# --- end of core ---

# --- OMPL global planner and the Navigator on it. OMPL's pkg-config flags carry -std=c++14, which would
# override C++17: its CMake config gives only include dirs and libraries. ---
find_package(ompl REQUIRED)
add_library(wheelchair_nav_ompl src/ompl/ompl_planner.cpp src/ompl/navigator.cpp src/ompl/explorer.cpp src/view_gain.cpp)
target_include_directories(wheelchair_nav_ompl SYSTEM PUBLIC ${OMPL_INCLUDE_DIRS})
target_link_libraries(wheelchair_nav_ompl wheelchair_nav_core ${OMPL_LIBRARIES})
# Random start/goal pairs in a world (default Intel): every planner's share solved and times.
add_executable(planner_bench tools/planner_bench_main.cpp)
target_include_directories(planner_bench PRIVATE ${wheelchair_sim_INCLUDE_DIRS})
target_link_libraries(planner_bench wheelchair_nav_ompl wheelchair_sim_core)
install(TARGETS wheelchair_nav_ompl planner_bench
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_ompl_planner test/test_ompl_planner.cpp)
  target_include_directories(test_ompl_planner PRIVATE src/ompl)
  target_link_libraries(test_ompl_planner wheelchair_nav_ompl gtest_main)
  catkin_add_gtest(test_explorer test/test_explorer.cpp)
  target_link_libraries(test_explorer wheelchair_nav_ompl gtest_main)
  catkin_add_gtest(test_view_gain test/test_view_gain.cpp)
  target_link_libraries(test_view_gain wheelchair_nav_ompl gtest_main)
  catkin_add_gtest(test_navigator test/test_navigator.cpp)
  target_include_directories(test_navigator PRIVATE ${wheelchair_sim_INCLUDE_DIRS})
  target_link_libraries(test_navigator wheelchair_nav_ompl wheelchair_sim_core gtest_main)
endif()
# --- end of OMPL planner ---

# --- exploration of a simulated world in lockstep: simulator + SLAM + navigation ---
add_library(wheelchair_nav_exploration src/exploration/exploration_run.cpp src/exploration/reachable_area.cpp)
target_include_directories(wheelchair_nav_exploration PUBLIC ${wheelchair_sim_INCLUDE_DIRS} ${slam_plugins_INCLUDE_DIRS})
target_link_libraries(wheelchair_nav_exploration wheelchair_nav_ompl wheelchair_sim_core slam_core)
add_executable(explore tools/explore_main.cpp)
target_link_libraries(explore wheelchair_nav_exploration slam_metrics slam_mrpt)
install(TARGETS wheelchair_nav_exploration explore
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_exploration_run test/test_exploration_run.cpp)
  target_link_libraries(test_exploration_run wheelchair_nav_exploration gtest_main)
  if(TARGET small_room_worlds)
    add_dependencies(test_exploration_run small_room_worlds)
  endif()
endif()
# --- end of exploration ---

# --- ROS skin: the MoveBase nodelet (nodelet_plugins.xml, exported in package.xml) ---
add_library(wheelchair_nav_nodelets src/ros/move_base_nodelet.cpp src/ros/explore_nodelet.cpp
  src/ros/costmap_nodelet.cpp src/ros/global_planner_nodelet.cpp src/ros/controller_nodelet.cpp
  src/ros/scan_observation.cpp src/ros/tf_pose.cpp src/ros/received_costmap.cpp)
target_include_directories(wheelchair_nav_nodelets PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(wheelchair_nav_nodelets wheelchair_nav_ompl wheelchair_ros_conversions ${catkin_LIBRARIES})
add_dependencies(wheelchair_nav_nodelets ${catkin_EXPORTED_TARGETS})
install(TARGETS wheelchair_nav_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
if(CATKIN_ENABLE_TESTING)
  # Simulator + SLAM + MoveBase in one manager explore the small room.
  find_package(rostest REQUIRED)
  add_rostest_gtest(test_explore_small_room test/explore_small_room.test test/test_explore_small_room.cpp)
  target_include_directories(test_explore_small_room PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_explore_small_room ${catkin_LIBRARIES})
  add_dependencies(test_explore_small_room wheelchair_nav_nodelets)
  # Simulator + SLAM + the Costmap, GlobalPlanner and Controller nodelets.
  add_rostest(test/nav_parts.test DEPENDENCIES wheelchair_nav_nodelets)
  # scripts/slam_compare on the small room (explore, run_circuit, slam_eval).
  catkin_add_nosetests(test/test_slam_compare.py)
endif()
install(PROGRAMS scripts/slam_compare DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# --- end of ROS skin ---
