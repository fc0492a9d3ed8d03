cmake_minimum_required(VERSION 3.10)
project(wheelchair_launch)
find_package(catkin REQUIRED COMPONENTS roslaunch)
catkin_package()

catkin_install_python(PROGRAMS scripts/keyboard_teleop DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY launch config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # Every launch file parses, and the packages, nodes and files it names exist.
  roslaunch_add_file_check(launch/sim.launch)
  roslaunch_add_file_check(launch/onboard.launch)
  roslaunch_add_file_check(launch/teleop_rviz.launch)
  roslaunch_add_file_check(launch/slam_compare.launch out:=/tmp/slam_compare)
  roslaunch_add_file_check(launch/optimise.launch config:=/tmp/c.yaml out_dir:=/tmp/o)
  catkin_add_nosetests(test/test_keyboard_teleop.py)
endif()
