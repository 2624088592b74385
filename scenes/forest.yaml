# forest: the paper's Forest environment.
#
# 54 x 54 m (GenerateForest(1)): discs, rectangles and elongated blocks
# scattered at least 1.5 m apart inside an outer wall. The person and the UAV
# start at the west side; the exit is on the east side, 48 m away.
#
# The map is committed and made by the generator: tests/engine/world_scenes_test.cc
# checks that the two agree. Every key not shown takes its default, as listed
# in open_area.yaml. Run it with
#   evacsim run scenes/forest.yaml --out out

# The free space: a ROS map_server map (PGM + YAML), relative to this file.
world: {map: maps/forest.yaml}

# The exit [x, y] (x to the east, y to the north, metres). The person is out
# when within 1 m of it.
goal: [51.0, 27.0]

# Start poses [x, y, yaw], yaw in radians (0 faces east). The UAV starts at
# rest 1.5 m ahead of the person, facing the same way.
start:
  human: [3.0, 27.0, 0.0]
  uav: [4.5, 27.0, 0.0]

guidance:
  method: context  # context | no-context

sim:
  dt: 0.1          # s
  max_time: 600.0  # s; a run that has not reached the exit by then fails
  seed: 1
