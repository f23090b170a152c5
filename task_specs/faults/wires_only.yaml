# Only the wires and the sensors vary: every pose exact, so PC latches and
# what a routing run measures is the routing (bench/routing.py's default).
wire_stiffness: 0.2
wire_friction: 0.2
proximity_noise: 1.0mm
proximity_dropout: 0.02
ft_noise: 0.2
