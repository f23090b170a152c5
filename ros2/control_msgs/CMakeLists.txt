cmake_minimum_required(VERSION 3.8)
project(control_msgs)

# The part of control_msgs 5.8.0 (ROS 2 Jazzy) that tactree's ros2 backend speaks, with the same fields and
# therefore the same type hashes as the published package, so goals reach a real ur_robot_driver and gripper driver.
find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(std_msgs REQUIRED)
find_package(trajectory_msgs REQUIRED)
find_package(action_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/JointTolerance.msg"
  "msg/JointComponentTolerance.msg"
  "msg/GripperCommand.msg"
  "msg/JointTrajectoryControllerState.msg"
  "action/FollowJointTrajectory.action"
  "action/GripperCommand.action"
  DEPENDENCIES builtin_interfaces std_msgs trajectory_msgs action_msgs
)

ament_package()
