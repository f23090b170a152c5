# One tick of a shared-autonomy grasp (thesis Fig. 5.1): the grip strength fed back and its band, the
# operator's intent before and after the deadband (Eq. 5.11-5.12), the two motors' duty cycles, each
# sensorized finger's gain (Eq. 5.3) and risk of instability (Sec. 5.5.5; NaN where undefined), sEMG dropouts.
std_msgs/Header header
float64 target
float64 tolerance
float64 strength
float64 sigma
float64 sigma_db
float64 duty_under
float64 duty_over
string[] fingers
float64[] gains
float64[] risk
uint32 dropouts
