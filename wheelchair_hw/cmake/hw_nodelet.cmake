# The Hw nodelet (issue #5): the ROS skin over the LiDAR and CAN drivers
# (nodelet_plugins.xml, exported in package.xml), its launch file and rostest.
# Needs the driver fragments (rplidar.cmake, can.cmake).
if(TARGET wheelchair_rplidar AND TARGET wheelchair_can AND TARGET wheelchair_lcm)
  add_library(wheelchair_hw_nodelet
    src/ros/hw_nodelet.cpp
    src/ros/hw_config.cpp
    src/ros/hw_parameters.cpp)
  target_include_directories(wheelchair_hw_nodelet PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(wheelchair_hw_nodelet wheelchair_rplidar wheelchair_can wheelchair_lcm wheelchair_ros_conversions
    ${catkin_LIBRARIES})
  add_dependencies(wheelchair_hw_nodelet ${catkin_EXPORTED_TARGETS})

  # Last byte of a revolution -> LaserScan delivered, through the real nodelet (needs a ROS master).
  add_executable(hw_latency_bench src/ros/hw_latency_bench_main.cpp)
  target_include_directories(hw_latency_bench PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(hw_latency_bench wheelchair_rplidar util ${catkin_LIBRARIES})
  add_dependencies(hw_latency_bench wheelchair_hw_nodelet)

  install(TARGETS wheelchair_hw_nodelet hw_latency_bench
    RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
    ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
  install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
  install(FILES launch/hw.launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/launch)

  if(CATKIN_ENABLE_TESTING)
    # The nodelet on the two emulators (scripts/), feeding slam_plugins/Slam
    # (found at run time: slam_plugins depends on this package, not the reverse).
    find_package(rostest REQUIRED)
    add_rostest_gtest(test_hw_nodelet test/hw_nodelet.test test/test_hw_nodelet.cpp)
    add_dependencies(test_hw_nodelet wheelchair_hw_nodelet)
    target_include_directories(test_hw_nodelet PRIVATE ${catkin_INCLUDE_DIRS})
    target_link_libraries(test_hw_nodelet wheelchair_lcm ${catkin_LIBRARIES})
  endif()
else()
  message(WARNING "wheelchair_hw: the Hw nodelet needs the RPLidar and CAN drivers; not built")
endif()
