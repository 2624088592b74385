# open_area: the scene that documents every key (scenes/simple.yaml is the
# default of `evacsim run`).
#
# An open hall of about 40 x 24 m (x to the east, y to the north, metres).
# The person and the guiding UAV start together at the west side; the exit is
# 29 m away on the north-east side. Copy this file to make your own scene:
# every key is shown below, and all but world, goal and start are optional
# (the values here are the defaults). An unknown or misspelt key is an error
# that names the key and its line. Run it with
#   evacsim run scenes/open_area.yaml --out out

# The free space, as a union of ellipses: center [x, y], semi-axes [a, b]
# along the ellipse's own frame, turned by angle_deg (counter-clockwise,
# degrees). Neighbouring ellipses must overlap: the route from the UAV start
# to the goal is the chain of fewest overlapping ellipses, with one waypoint
# inside each pair. Instead of ellipses, a world can be a ROS map_server
# grid map (map: PATH, relative to this file, as scenes/simple.yaml) or a
# building mesh flattened for the planner (mesh: {...}, with furniture: for
# the messiness levels; scenes/campus.yaml shows every key of both).
world:
  ellipses:
    - {center: [9.0, 12.0], axes: [10.0, 11.5], angle_deg: 0}   # west part
    - {center: [20.0, 12.0], axes: [10.0, 11.5], angle_deg: 0}  # middle
    - {center: [31.0, 12.0], axes: [10.0, 11.5], angle_deg: 0}  # east part

# The exit [x, y]. The person is out when within 1 m of it.
goal: [33.0, 16.0]

# Start poses [x, y, yaw], yaw in radians (0 faces east, pi/2 north).
# The UAV starts at rest, here 1.5 m ahead of the person and in their view.
start:
  human: [5.0, 8.0, 0.0]
  uav: [6.5, 8.0, 0.0]

# The guide: a viewpoint-constrained NMPC (DESIGN.md, "The method").
guidance:
  method: context          # context | no-context | hand-off (no-context sets context_sum to 0;
                           # hand-off: no UAV, the person follows checkpoints on the route)
  viewpoint_distance: 2.0  # r: the viewpoint is this far ahead of the person (m)
  viewpoint_margin: 0.5    # ...but stays this far short of the first wall in its sight (m)
  viewpoint: ahead         # ahead: along the route while the person faces back along it;
                           # heading: always along the person's heading (the paper's Eq. 1)
  solver: structured       # the NMPC backend: structured (the stage-wise interior point,
                           # with Ipopt as its per-step fallback; the default) or ipopt
                           # (`--solver` overrides it)
  control_weight: 0.1      # g: weight of |u|^2
  personal_space: 1.3      # rho: the UAV is kept out of this disc around the person (m)...
  personal_space_weight: 4.0  # ...by a penalty of this weight (0: off)
  lookahead: 3.0           # the sequential goal is held at most this far ahead (m)
  beta: 4.0                # sigmoid steepness
  c: 4.0                   # sigmoid offset
  gamma: 0.95              # T_k = 1 - gamma^k
  steps: 40                # N: steps in the horizon
  horizon: 5.0             # horizon length (s)
  v_max: 2.0               # UAV speed limit (m/s)
  omega_max: 1.5           # turn-rate limit (rad/s)
  a_max: 1.5               # acceleration limit (m/s^2)
  alpha_max: 3.0           # turn-acceleration limit (rad/s^2)
  context_sum: 0.0         # sum of P_context of turning points in range (none in a hall)
  context_weights: [0.05, 0.10, 0.15, 0.20]  # map and mesh worlds: P_context of a quarter,
                           # T, cross and other turn; one number gives all four the same
  context_radius: 3.0      # m: the turns within this distance of the UAV are summed

# The simulated person: a cone of view with line of sight. Seeing the UAV more
# than stop_distance away, they walk toward it; otherwise they turn to scan.
# (Mesh worlds also have `vision`: the person follows their rendered view,
# perception_rate looks a second; and `keys`: a key file, keys_file, replayed,
# turning at turn_rate. See DESIGN.md, "Who is guided".)
human:
  model: cone        # cone | vision | keys
  fov_deg: 90.0      # field of view (degrees)
  range: 7.5         # viewing distance (m)
  speed: 1.0         # walking speed (m/s)
  stop_distance: 1.0 # they stop this close to the UAV (m)
  scan_rate: 0.8     # turn rate while scanning (rad/s)
  turn_rate: 1.2     # keys: turn rate while a turn key is held (rad/s)
  perception_rate: 10 # vision: looks per second (Hz)
  eye_height: 1.6    # mesh worlds: sight starts this high above the floor (m)

# The UAV: in a mesh world it flies at this fixed height above the floor; its
# radius inflates the obstacles of a map or mesh world's offline map.
uav:
  height: 1.8   # m
  radius: 0.25  # m

# A pose source like the paper's Local Positioning System (Sec. IV-D): the
# planner and trajectory.csv get the positions of the person and the UAV
# sampled at `rate` Hz (each held until the next) with an error uniform in
# [-noise, +noise] m on each axis, drawn from sim.seed. Absent (as here), both
# get the exact poses; `tracking: {}` is 10 Hz and 0.1 m (scenes/corridor_l.yaml).
# tracking: {rate: 10, noise: 0.1}

# The simulation: control period, time cap and random seed.
sim:
  dt: 0.1          # s
  max_time: 300.0  # s; a run that has not reached the exit by then fails
  stall_time: 120.0  # s; a run whose person stands within 0.5 m this long ends, failed (0: off)
  seed: 0
