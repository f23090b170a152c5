# control_msgs 5.8.0 (ROS 2 Jazzy), fields only: a tolerance on one joint [rad or m, /s, /s²].
string name
float64 position
float64 velocity
float64 acceleration
