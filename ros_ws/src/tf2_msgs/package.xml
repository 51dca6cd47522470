<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>tf2_msgs</name>
  <version>0.36.6</version>
  <description>tf2_msgs/msg/TFMessage only, the message of /tf and /tf_static (the definition of ros2/geometry2's
    tf2_msgs, BSD-3-Clause, Jazzy branch; its services and actions are left out). Built here because the pip
    wheels of ROS 2 Jazzy have no tf2_msgs (shared/notes/ROS2_FROM_PIP.md); the type and its RIHS01 hash are
    those of the upstream message.</description>
  <maintainer email="tvsim-dev@example.com">tvsim developers</maintainer>
  <license>BSD-3-Clause</license>
  <url type="repository">https://github.com/ros2/geometry2</url>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>
  <depend>geometry_msgs</depend>
  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
