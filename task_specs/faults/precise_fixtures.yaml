# The same cell with precise fixtures: holders and clips on dowel pins and
# branches against an end stop in the warehouse (a third of
# thesis_cell.yaml's pose errors or less); wires and sensors as there.
holder_pose: {position: 0.3mm, yaw: 0.2deg}
clip_pose: {position: 0.3mm, yaw: 0.5deg}
branch_pose: {position: 0.5mm, yaw: 0.5deg}
wire_stiffness: 0.2
wire_friction: 0.2
tactile_noise: 0.02
proximity_noise: 1.0mm
proximity_dropout: 0.02
camera_noise: 0.5mm
ft_bias: 0.5
ft_noise: 0.2
