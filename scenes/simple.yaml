# simple: the paper's Simple environment, an office-like floor.
#
# 54 x 54 m (GenerateSimple(1)): 3 m corridors in a Z from the west wall to
# the east wall, with two side corridors and rooms behind 1.2 m doors. The
# person and the UAV start at the west end of the lower corridor; the exit is
# at the east end of the upper one, 56 m away.
#
# The map is committed and made by the generator: tests/engine/world_scenes_test.cc
# checks that the two agree. Every key not shown takes its default, as listed
# in open_area.yaml. Run it with
#   evacsim run scenes/simple.yaml --out out

# The free space: a ROS map_server map (PGM + YAML), relative to this file.
world: {map: maps/simple.yaml}

# The exit [x, y] (x to the east, y to the north, metres). The person is out
# when within 1 m of it.
goal: [52.0, 36.7]

# Start poses [x, y, yaw], yaw in radians (0 faces east). The UAV starts at
# rest 1.5 m ahead of the person, facing the same way.
start:
  human: [1.5, 13.0, 0.0]
  uav: [3.0, 13.0, 0.0]

guidance:
  method: context  # context | no-context

sim:
  dt: 0.1          # s
  max_time: 600.0  # s; a run that has not reached the exit by then fails
  seed: 1
