# control_msgs 5.8.0 (ROS 2 Jazzy), fields only: gap [m] and largest squeeze [N].
float64 position
float64 max_effort
