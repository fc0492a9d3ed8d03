# The Python device emulators (RPLidar, SLCAN adapter + motor controller) and their tests.
catkin_install_python(PROGRAMS scripts/rplidar_emulator scripts/slcan_emulator
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
if(CATKIN_ENABLE_TESTING)
  catkin_add_nosetests(test/test_rplidar_emulator.py)
  catkin_add_nosetests(test/test_slcan_emulator.py)
endif()
