# A scalar gain of a controller (e.g. the HMM-modulated shared-autonomy gain).
std_msgs/Header header
string name
float64 gain
