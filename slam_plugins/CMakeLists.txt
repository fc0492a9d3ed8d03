cmake_minimum_required(VERSION 3.10)
project(slam_plugins)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

set(ROS_COMPONENTS roscpp rosbag pluginlib nodelet sensor_msgs nav_msgs geometry_msgs tf2_ros tf2_msgs)
find_package(catkin REQUIRED COMPONENTS wheelchair_hw wheelchair_sim ${ROS_COMPONENTS})
find_package(Eigen3 REQUIRED)
find_package(Ceres REQUIRED)  # the graph backend's pose-graph optimiser

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES slam_core slam_metrics slam_evaluation slam_mrpt
  CATKIN_DEPENDS wheelchair_hw ${ROS_COMPONENTS}
)

# ROS-free core: the interface, the shared bookkeeping and every backend
# (src/*.cpp and src/<backend>/*.cpp).
include_directories(include ${wheelchair_hw_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR})
file(GLOB SLAM_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(slam_core ${SLAM_CORE_SOURCES})
target_link_libraries(slam_core ${wheelchair_hw_LIBRARIES})
target_link_libraries(slam_core Ceres::ceres)

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_slam_core test/test_slam_backend_base.cpp test/test_slam_config.cpp)
  target_include_directories(test_slam_core PRIVATE ${wheelchair_sim_INCLUDE_DIRS})
  target_link_libraries(test_slam_core slam_core ${wheelchair_sim_LIBRARIES} gtest_main)
endif()

# --- likelihood_field (block owned by the map core / likelihood_field backend) ---
if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_likelihood_field test/test_map_core.cpp test/test_likelihood_field_slam.cpp TIMEOUT 300)
  target_include_directories(test_likelihood_field PRIVATE ${wheelchair_sim_INCLUDE_DIRS})
  target_link_libraries(test_likelihood_field slam_core ${wheelchair_sim_LIBRARIES} gtest_main)
  target_compile_definitions(test_likelihood_field PRIVATE SLAM_PLUGINS_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")
  # The map core's portable code paths (what CPUs without SSE2 run), built
  # from the same sources without SSE2 and held to the same tests.
  catkin_add_gtest(test_map_core_portable test/test_map_core.cpp src/distance_field.cpp src/occupancy_map.cpp
    src/scan_matcher.cpp)
  target_compile_definitions(test_map_core_portable PRIVATE SLAM_PLUGINS_NO_SSE)
  target_link_libraries(test_map_core_portable ${wheelchair_hw_LIBRARIES} gtest_main)
endif()
# --- end of likelihood_field ---

# --- particle_filter (block owned by the particle_filter backend) ---
if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_particle_filter test/test_particle_filter_parts.cpp test/test_particle_filter_slam.cpp
    TIMEOUT 600)
  target_include_directories(test_particle_filter PRIVATE ${wheelchair_sim_INCLUDE_DIRS})
  target_link_libraries(test_particle_filter slam_core ${wheelchair_sim_LIBRARIES} gtest_main)
endif()
# --- end of particle_filter ---

# --- graph (block owned by the graph backend) ---
if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_graph_slam test/test_graph_slam_parts.cpp test/test_graph_slam.cpp TIMEOUT 600)
  target_include_directories(test_graph_slam PRIVATE ${wheelchair_sim_INCLUDE_DIRS})
  target_link_libraries(test_graph_slam slam_core ${wheelchair_sim_LIBRARIES} gtest_main)
endif()
# --- end of graph ---

# --- metrics (block owned by the metrics library) ---
# slam_metrics: ROS-free relative (Kümmerle), global, ATE errors, the
# placement objective and the resource sampler (src/metrics/*.cpp).
file(GLOB SLAM_METRICS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/metrics/*.cpp)
add_library(slam_metrics ${SLAM_METRICS_SOURCES})
find_package(Threads REQUIRED)
target_link_libraries(slam_metrics ${wheelchair_hw_LIBRARIES} Threads::Threads)
add_executable(slam_metrics_tool src/metrics/tools/slam_metrics_tool_main.cpp)
target_link_libraries(slam_metrics_tool slam_metrics)
install(TARGETS slam_metrics slam_metrics_tool
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  get_filename_component(METRICS_DATASETS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../../shared/datasets ABSOLUTE)
  file(GLOB SLAM_METRICS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/metrics/test_*.cpp)
  list(FILTER SLAM_METRICS_TESTS EXCLUDE REGEX "test_evo_crosscheck")
  catkin_add_gtest(test_slam_metrics ${SLAM_METRICS_TESTS})
  target_link_libraries(test_slam_metrics slam_metrics gtest_main)
  target_compile_definitions(test_slam_metrics PRIVATE DATASETS_DIR="${METRICS_DATASETS_DIR}"
    SLAM_METRICS_TOOL="$<TARGET_FILE:slam_metrics_tool>")
  add_dependencies(test_slam_metrics slam_metrics_tool)

  # Our numbers against evo's (evo_ape / evo_rpe from the virtualenv that
  # `make setup` makes); fails when evo is missing.
  set(EVO_VENV ${CMAKE_BINARY_DIR}/venv CACHE PATH "virtualenv with evo for the metrics cross-check")
  catkin_add_gtest(test_evo_crosscheck test/metrics/test_evo_crosscheck.cpp TIMEOUT 300)
  target_link_libraries(test_evo_crosscheck slam_metrics gtest_main)
  target_compile_definitions(test_evo_crosscheck PRIVATE EVO_VENV="${EVO_VENV}"
    EVO_STATS_PY="${CMAKE_CURRENT_SOURCE_DIR}/test/metrics/evo_stats.py")
endif()
# --- end of metrics ---

# --- evaluation and the ROS skin (block owned by the lead) ---
# slam_evaluation: runs a backend over a Dataset and scores it (ROS-free).
file(GLOB SLAM_EVALUATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/evaluation/*.cpp)
add_library(slam_evaluation ${SLAM_EVALUATION_SOURCES})
target_link_libraries(slam_evaluation slam_core slam_metrics)

# The ROS skin: bag reading, the pluginlib export, nodelets, tools.
add_library(slam_plugins_ros src/ros/bag_dataset.cpp)
target_include_directories(slam_plugins_ros PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(slam_plugins_ros slam_core wheelchair_ros_conversions ${catkin_LIBRARIES})

add_library(slam_backend_plugins src/ros/plugins.cpp)
target_include_directories(slam_backend_plugins PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(slam_backend_plugins slam_core ${catkin_LIBRARIES})

add_executable(slam_eval tools/slam_eval_main.cpp)
target_include_directories(slam_eval PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(slam_eval slam_plugins_ros slam_evaluation ${catkin_LIBRARIES})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_bag_dataset test/test_bag_dataset.cpp)
  target_include_directories(test_bag_dataset PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_bag_dataset slam_plugins_ros ${catkin_LIBRARIES} gtest_main)
  target_compile_definitions(test_bag_dataset PRIVATE SLAM_EVAL="$<TARGET_FILE:slam_eval>")
  add_dependencies(test_bag_dataset slam_eval slam_backend_plugins)
endif()

install(TARGETS slam_core slam_evaluation slam_plugins_ros slam_backend_plugins slam_eval
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
# --- end of evaluation and the ROS skin ---

# --- mrpt backends (block owned by the MRPT wrappers) ---
# slam_mrpt: the mrpt_icp and mrpt_rbpf backends, thin wrappers of MRPT 2's
# CMetricMapBuilderICP / CMetricMapBuilderRBPF (Debian's libmrpt-dev), kept
# out of slam_core so that nothing else links MRPT (src/mrpt/*.cpp). Their
# headers are MRPT-free except mrpt_conversions.h.
find_package(mrpt-slam REQUIRED)
file(GLOB SLAM_MRPT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/mrpt/*.cpp)
add_library(slam_mrpt ${SLAM_MRPT_SOURCES})
target_link_libraries(slam_mrpt slam_core mrpt::slam)
target_link_libraries(slam_backend_plugins slam_mrpt)
install(TARGETS slam_mrpt
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_mrpt_backends test/mrpt/test_mrpt_backends.cpp TIMEOUT 900)
  target_include_directories(test_mrpt_backends PRIVATE ${wheelchair_sim_INCLUDE_DIRS})
  target_link_libraries(test_mrpt_backends slam_mrpt ${wheelchair_sim_LIBRARIES} gtest_main)
endif()
# --- end of mrpt backends ---

# --- nodelets (block owned by the Slam and LaserMerger nodelets) ---
# slam_nodelets: the Slam and LaserMerger nodelets (nodelet_plugins.xml,
# exported in package.xml). The geometry (ScanMerger) and the native map file
# (NativeMapFile) are ROS-free, in slam_core (src/*.cpp).
find_package(std_srvs REQUIRED)
add_library(slam_nodelets src/ros/slam_nodelet.cpp src/ros/laser_merger_nodelet.cpp src/ros/ros_parameters.cpp)
target_include_directories(slam_nodelets PRIVATE ${catkin_INCLUDE_DIRS} ${std_srvs_INCLUDE_DIRS})
target_link_libraries(slam_nodelets slam_core wheelchair_ros_conversions ${catkin_LIBRARIES})
# The nodelet loads backends through pluginlib: build them with it.
add_dependencies(slam_nodelets slam_backend_plugins)
install(TARGETS slam_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY launch config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_slam_nodelet_core test/test_scan_merger.cpp test/test_native_map_file.cpp)
  target_link_libraries(test_slam_nodelet_core slam_core gtest_main)

  # Simulator + LaserMerger + Slam in one manager, checked by Python nodes.
  find_package(rostest REQUIRED)
  add_rostest(test/slam_nodelet.test DEPENDENCIES slam_nodelets slam_backend_plugins wheelchair_sim_nodelet)
  add_rostest(test/laser_merger.test DEPENDENCIES slam_nodelets slam_backend_plugins wheelchair_sim_nodelet)
endif()
# --- end of nodelets ---
