# The pip wheels' exported interface targets carry the include paths of the machine they were built on
# (/opt/python/cp311-cp311/...). tvsim_fix_wheel_includes(pkg ...) rewrites them to this interpreter's
# include folders, so nothing outside the repository is needed (shared/notes/ROS2_FROM_PIP.md).
# Used by msgs/CMakeLists.txt and ros_ws/src/tf2_msgs/CMakeLists.txt; call it after find_package(Python3 ... NumPy).
function(tvsim_fix_wheel_includes)
  set(_baked_py_inc "/opt/python/cp311-cp311/include/python3.11")
  set(_baked_np_inc "/opt/python/cp311-cp311/lib/python3.11/site-packages/numpy/_core/include")
  foreach(_pkg IN LISTS ARGN)
    foreach(_tgt IN LISTS ${_pkg}_TARGETS)
      if(TARGET ${_tgt})
        get_target_property(_incs ${_tgt} INTERFACE_INCLUDE_DIRECTORIES)
        if(_incs)
          list(TRANSFORM _incs REPLACE "^${_baked_py_inc}$" "${Python3_INCLUDE_DIRS}")
          list(TRANSFORM _incs REPLACE "^${_baked_np_inc}$" "${Python3_NumPy_INCLUDE_DIRS}")
          set_target_properties(${_tgt} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_incs}")
        endif()
      endif()
    endforeach()
  endforeach()
endfunction()
