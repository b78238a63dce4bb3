<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>upfc_ros</name>
  <version>0.1.0</version>
  <description>A power grid with a UPFC (unified power flow controller) simulated as a ROS 2 node graph: a plant node integrating a multi-machine power system at 1 ms, and controller nodes (AC/DC voltage regulator, lead-lag and backstepping dampers, adaptive parameter estimator) that can be stopped, restarted or swapped while it runs; runs are recorded to MCAP and replayed.</description>
  <maintainer email="upfc_ros@example.com">upfc_ros maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>upfc_ros_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-tqdm</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
