cmake_minimum_required(VERSION 3.16)
project(tvsim_msgs NONE)
enable_language(C CXX)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter Development NumPy)

# The pip wheels' exported interface targets carry the include paths of the machine
# they were built on (/opt/python/cp311-cp311/...). Rewrite them to this interpreter's
# include folders so nothing outside the repository is needed (shared/notes/ROS2_FROM_PIP.md).
set(_tvsim_baked_py_inc "/opt/python/cp311-cp311/include/python3.11")
set(_tvsim_baked_np_inc "/opt/python/cp311-cp311/lib/python3.11/site-packages/numpy/_core/include")
foreach(_pkg builtin_interfaces std_msgs)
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

file(GLOB _tvsim_msg_files RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}" "${CMAKE_CURRENT_SOURCE_DIR}/msg/*.msg")
list(SORT _tvsim_msg_files)

rosidl_generate_interfaces(${PROJECT_NAME}
  ${_tvsim_msg_files}
  DEPENDENCIES std_msgs builtin_interfaces
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
