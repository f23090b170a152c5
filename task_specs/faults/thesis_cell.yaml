# The uncertainty judged closest to the thesis's cell (§3.4.2: "local pose
# uncertainty", "small geometric and compliance variations"), as σ of a
# Gaussian per trial. 3D-printed holders and clips are placed on the jig board
# from CAD, so their registration error is about a millimetre; branches are
# hung in the warehouse by hand, so they are looser; wires vary from batch to
# batch; the sensors carry their usual noise. Use it with
#   tactree bench SPEC --faults task_specs/faults/thesis_cell.yaml ...
holder_pose: {position: 1.0mm, yaw: 0.5deg}
clip_pose: {position: 1.0mm, yaw: 1deg}
branch_pose: {position: 2.0mm, yaw: 2deg}
wire_stiffness: 0.2
wire_friction: 0.2
tactile_noise: 0.02
proximity_noise: 1.0mm
proximity_dropout: 0.02
camera_noise: 0.5mm
ft_bias: 0.5
ft_noise: 0.2
