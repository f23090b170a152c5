# The sEMG samples an armband streamed since the previous chunk, row-major (samples x channels); none while it is out.
std_msgs/Header header
uint32 channels
float64[] samples
