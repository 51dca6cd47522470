cmake_minimum_required(VERSION 3.16)
project(tf2_msgs NONE)
enable_language(C CXX)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(geometry_msgs REQUIRED)
find_package(std_msgs REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter Development NumPy)

include(${CMAKE_CURRENT_SOURCE_DIR}/../../../msgs/cmake/wheel_include_paths.cmake)
tvsim_fix_wheel_includes(builtin_interfaces std_msgs geometry_msgs)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/TFMessage.msg"
  DEPENDENCIES geometry_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
