cmake_minimum_required(VERSION 3.10)
project(bag_msgs)

find_package(catkin REQUIRED COMPONENTS
  message_generation std_msgs geometry_msgs sensor_msgs trajectory_msgs)

# DIRECTORY without FILES picks up every .msg / .srv in the folder.
add_message_files(DIRECTORY msg)
add_service_files(DIRECTORY srv)
generate_messages(DEPENDENCIES std_msgs geometry_msgs sensor_msgs trajectory_msgs)

catkin_package(CATKIN_DEPENDS message_runtime std_msgs geometry_msgs sensor_msgs trajectory_msgs)
