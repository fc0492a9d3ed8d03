cmake_minimum_required(VERSION 3.10)
project(wheelchair_tests)
find_package(catkin REQUIRED)
catkin_package()

catkin_install_python(PROGRAMS scripts/graph_check scripts/rviz_check scripts/onboard_check
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest(test/graph_in_sim.test)
  # wheelchair_nav's gtest node checks it.
  add_rostest(test/explore_in_sim.test DEPENDENCIES test_explore_small_room)
  add_rostest(test/rviz_xvfb.test)
  add_rostest(test/onboard_on_emulators.test)
  # placement_opt's gtest node checks it (built by `make tests`, or here by run_tests).
  add_rostest(test/optimise_in_launch.test DEPENDENCIES test_optimiser_nodelet)
endif()
