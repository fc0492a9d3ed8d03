cmake_minimum_required(VERSION 3.10)
project(wheelchair_hw)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

# The ROS messages are only for the conversions library (the ROS skin); the
# core library wheelchair_model never sees them.
set(ROS_COMPONENTS roscpp sensor_msgs nav_msgs geometry_msgs tf2_msgs nodelet pluginlib tf2_ros std_msgs)
find_package(catkin REQUIRED COMPONENTS ${ROS_COMPONENTS})
find_package(yaml-cpp REQUIRED)
find_package(PNG REQUIRED)

# wheelchair_ros_conversions is deliberately not in LIBRARIES (nor the ROS
# packages in CATKIN_DEPENDS): ${wheelchair_hw_LIBRARIES} is what every
# ROS-free core links, so it must stay free of ROS. ROS skins in this
# workspace link the target wheelchair_ros_conversions by name.
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES wheelchair_model yaml-cpp
)

include_directories(include)

# ROS-free core: types, chair model, sensor configuration, URDF.
add_library(wheelchair_model
  src/config_reader.cpp
  src/polygon.cpp
  src/placement_perimeter.cpp
  src/wheelchair_model.cpp
  src/sensor_config.cpp
  src/urdf_writer.cpp
  src/atomic_file.cpp
  src/make_directories.cpp
  src/json_object.cpp
  src/occupancy_grid.cpp
  src/image_file.cpp
  src/map_file.cpp
  src/map_picture.cpp
  src/tum_file.cpp
)
target_link_libraries(wheelchair_model yaml-cpp PNG::PNG)

add_executable(write_urdf src/write_urdf_main.cpp)
target_link_libraries(write_urdf wheelchair_model)

# ROS skin: the one place where plain types become ROS messages and back.
add_library(wheelchair_ros_conversions src/ros/ros_conversions.cpp)
target_include_directories(wheelchair_ros_conversions PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(wheelchair_ros_conversions PUBLIC wheelchair_model ${catkin_LIBRARIES})
add_dependencies(wheelchair_ros_conversions ${catkin_EXPORTED_TARGETS})

install(TARGETS wheelchair_model wheelchair_ros_conversions write_urdf
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

# Drivers (issue #5), each in its own fragment: ROS-free libraries and their tests.
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/rplidar.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/can.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/lcm.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/hw_nodelet.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/emulators.cmake)

if(CATKIN_ENABLE_TESTING)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(URDFDOM REQUIRED urdfdom)
  catkin_add_gtest(test_wheelchair_model
    test/test_pose2d.cpp
    test/test_placement_perimeter.cpp
    test/test_sensor_config.cpp
    test/test_urdf_writer.cpp
    test/test_json_object.cpp
    test/test_usage_error.cpp)
  target_include_directories(test_wheelchair_model PRIVATE ${URDFDOM_INCLUDE_DIRS})
  target_link_libraries(test_wheelchair_model wheelchair_model ${URDFDOM_LIBRARIES} gtest_main)

  catkin_add_gtest(test_ros_conversions test/test_ros_conversions.cpp)
  target_link_libraries(test_ros_conversions wheelchair_ros_conversions gtest_main)
endif()
