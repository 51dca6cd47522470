cmake_minimum_required(VERSION 3.16)
project(tf2_msgs NONE)
enable_language(C CXX)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(geometry_msgs REQUIRED)
find_package(std_msgs REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter Development NumPy)

# As msgs/CMakeLists.txt: the wheels' interface targets carry the include paths of the machine they
# were built on; rewrite them to this interpreter's (shared/notes/ROS2_FROM_PIP.md).
set(_tvsim_baked_py_inc "/opt/python/cp311-cp311/include/python3.11")
set(_tvsim_baked_np_inc "/opt/python/cp311-cp311/lib/python3.11/site-packages/numpy/_core/include")
foreach(_pkg builtin_interfaces std_msgs geometry_msgs)
  foreach(_tgt IN LISTS ${_pkg}_TARGETS)
    if(TARGET ${_tgt})
      get_target_property(_incs ${_tgt} INTERFACE_INCLUDE_DIRECTORIES)
      if(_incs)
        list(TRANSFORM _incs REPLACE "^${_tvsim_baked_py_inc}$" "${Python3_INCLUDE_DIRS}")
        list(TRANSFORM _incs REPLACE "^${_tvsim_baked_np_inc}$" "${Python3_NumPy_INCLUDE_DIRS}")
        set_target_properties(${_tgt} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_incs}")
      endif()
    endif()
  endforeach()
endforeach()

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/TFMessage.msg"
  DEPENDENCIES geometry_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
