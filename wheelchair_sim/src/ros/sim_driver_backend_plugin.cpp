// The simulator as a driver backend of the Hw nodelet (driver_backends.xml).
#include <pluginlib/class_list_macros.hpp>

#include "wheelchair_sim/sim_driver_backend.h"

PLUGINLIB_EXPORT_CLASS(wheelchair_sim::SimDriverBackend, wheelchair_hw::DriverBackend)
