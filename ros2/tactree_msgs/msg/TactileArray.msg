# Taxel voltages of a sensorized finger, row-major, and the contact indicator of Eq. 3.1-3.2.
std_msgs/Header header
uint32 rows
uint32 cols
float64 pitch
float64[] voltages
float64 indicator
