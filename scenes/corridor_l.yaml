# corridor_l: the paper's real-world L-shaped corridor (Sec. IV-D, SUTD).
#
# A scan-like mesh of the 5 x 24 m test area (assets/corridor_l/corridor_l.ply,
# made by assets/corridor_l/generate.py; tests/assets checks the two agree
# byte for byte): a 2.4 m corridor runs 24 m east from the start (x 0-24,
# y 0-2.4) and turns north at its far end into a short leg (x 21.6-24, up to
# y = 5) that ends at the exit door. The person starts at the west end; the
# exit is at the end of the turn, 24.6 m along the corridor. No furniture: the
# experiment had no messiness levels. Every key not shown takes its default,
# as listed in open_area.yaml. Run it with
#   evacsim run scenes/corridor_l.yaml --out out

# The world: the mesh, flattened into a grid map at the UAV's flying band.
world:
  mesh:
    file: ../assets/corridor_l/corridor_l.ply   # relative to this file
    up: z                                       # axis that is up in the file
    units_to_meters: 1.0
    cell: 0.1                                   # grid cell of the flattened map, m
    height_band: [0.1, 2.05]                    # obstacles between these heights above the local floor

messiness: zero  # the only level here (no furniture section)

# The UAV flies at a fixed height (the map is flattened around it).
uav: {height: 1.8, radius: 0.25}

# The exit [x, y] (x to the east, y to the north, metres), 1 m inside the
# exit door at the end of the short leg. The person is out when within 1 m
# of it.
goal: [22.8, 4.0]

# Start poses [x, y, yaw], yaw in radians (0 faces east). The UAV starts at
# rest 1.5 m ahead of the person, facing the same way.
start:
  human: [1.0, 1.2, 0.0]
  uav: [2.5, 1.2, 0.0]

# The paper: "Since there is only one type of turn in the environment, the
# contextual weight in Eq. p_value is fixed at 0.1." One number gives every
# turn type that weight (a list gives [quarter, T, cross, other]; the default
# is the paper's 0.05, 0.10, 0.15, 0.20 of the 2D maps).
guidance: {method: context, context_weights: 0.1}  # method: context | no-context

# What the planner and the log see of the two positions: the experiment
# tracked the person and the UAV with Crazyflie's Local Positioning System,
# poses at 10 Hz within +-10 cm. The source samples the true positions at
# `rate` Hz and holds each sample until the next, with an error uniform in
# [-noise, +noise] m on each axis from sim.seed; trajectory.csv gains its
# tracked_* columns. Without this section both see the exact poses.
tracking: {rate: 10, noise: 0.1}

# dt and max_time in s; a run that has not reached the exit by max_time fails.
sim: {dt: 0.1, max_time: 600.0, seed: 1}
