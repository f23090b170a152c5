# One tick of a human-in-the-loop programming session (thesis Fig. 4.5, 4.7-4.10): the FSM state (1-4), the
# other forearm's co-contraction gamma (0-100), the discrete decoder's gesture, the continuous decoder's sigma
# (NaN outside State 3), the vibration motor's intensity and the picking option shown.
std_msgs/Header header
uint8 state
float64 gamma
string gesture
float64 sigma
float64 vibration
uint32 selection
