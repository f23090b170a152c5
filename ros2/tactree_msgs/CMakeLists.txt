cmake_minimum_required(VERSION 3.8)
project(tactree_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(std_msgs REQUIRED)
find_package(unique_identifier_msgs REQUIRED)
find_package(action_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/TactileArray.msg"
  "msg/HmmPosterior.msg"
  "msg/Gain.msg"
  "msg/GraspLoop.msg"
  "msg/EmgChunk.msg"
  "msg/ProgrammingTick.msg"
  "srv/StepWorld.srv"
  "srv/ResetWorld.srv"
  "srv/Vibrate.srv"
  "srv/EmgCalibration.srv"
  "srv/DescribeHand.srv"
  "action/ToolCycle.action"
  "action/HandVelocity.action"
  DEPENDENCIES builtin_interfaces std_msgs unique_identifier_msgs action_msgs
)

ament_package()
