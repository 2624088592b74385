# maze: the paper's Maze environment.
#
# 54 x 54 m (GenerateMaze(1)): 16 x 16 corridors 3 m wide between 0.3 m walls,
# with quarter turns, T-junctions, crossings and dead ends. The person and the
# UAV start in the south-west corner cell; the exit is in a cell on the east
# side, 56 m away.
#
# The map is committed and made by the generator: tests/engine/world_scenes_test.cc
# checks that the two agree. Every key not shown takes its default, as listed
# in open_area.yaml. Run it with
#   evacsim run scenes/maze.yaml --out out

# The free space: a ROS map_server map (PGM + YAML), relative to this file.
world: {map: maps/maze.yaml}

# The exit [x, y] (x to the east, y to the north, metres). The person is out
# when within 1 m of it.
goal: [51.7, 28.6]

# Start poses [x, y, yaw], yaw in radians (0 faces east). The UAV starts at
# rest 1.5 m ahead of the person, facing the same way.
start:
  human: [1.5, 2.2, 0.0]
  uav: [3.0, 2.2, 0.0]

guidance:
  method: context  # context | no-context

sim:
  dt: 0.1          # s
  max_time: 600.0  # s; a run that has not reached the exit by then fails
  seed: 1
