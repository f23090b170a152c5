# Posterior probability of each hidden state of an HMM, and the most likely one.
std_msgs/Header header
string model
string[] states
float64[] probabilities
uint32 most_likely
