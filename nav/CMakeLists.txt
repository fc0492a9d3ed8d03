cmake_minimum_required(VERSION 3.10)
project(wheelchair_nav)
find_package(catkin REQUIRED)
catkin_package()
