# campus: the paper's simulated campus floor (Sec. IV-C), 110 x 40 m.
#
# A scan-like mesh (assets/campus/campus.ply, made by assets/campus/generate.py;
# tests/assets checks the two agree byte for byte). The person and the UAV
# start at the bottom left of the floor, facing east; the exit is at the east
# wall. Four pathways lead there (lengths 118, 114, 127, 153 m): the corridors S, M1,
# M2 and N run from the west hall (start, reception desk) to the east hall
# (exit) between blocks of rooms; M1 and M2 pass either side of the atrium, a
# void behind a glass balustrade with pillars round it; a stair core stands
# east of the atrium. Every opening on a pathway is at least 2 m wide and
# 2.5 m high. Every key not shown takes its default, as listed in
# open_area.yaml. Run it with
#   evacsim run scenes/campus.yaml --out out

# The world: the mesh, flattened into a grid map at the UAV's flying band, and
# where the messiness levels put furniture.
world:
  mesh:
    file: ../assets/campus/campus.ply   # relative to this file; any format assimp reads
    up: z                               # axis that is up as written in the file (x|y|z); without
                                        # it, the file's declaration, else found from the floor
    units_to_meters: 1.0                # times the file's own unit (Collada <unit meter>)
    cell: 0.1                           # grid cell of the flattened map, m
    height_band: [0.1, 2.05]            # obstacles between these heights above the local floor
                                        # (default: 0.1 to uav.height + uav.radius)
    # bounds: [[0, 0], [110, 40]]       # the area to map (default: the building's extent)
    # missing_floor: auto               # auto | unknown | free: what a cell without floor is
  furniture:                            # where the messiness levels place furniture
    count: 40                           # pieces at medium and high
    zones:                              # rectangles [[x0, y0], [x1, y1]] along the pathways where pieces may stand
      - [[14.0, 0.4], [58.0, 3.8]]         # corridor S, west of its fire door
      - [[62.0, 0.4], [94.0, 3.8]]         # corridor S, east of it
      - [[14.0, 12.2], [83.0, 14.8]]       # corridor M1
      - [[30.5, 15.0], [63.5, 17.2]]       # the atrium's south edge
      - [[30.5, 22.8], [63.5, 25.0]]       # the atrium's north edge
      - [[22.0, 25.2], [94.0, 27.8]]       # corridor M2
      - [[14.0, 36.2], [48.0, 39.5]]       # corridor N, west of its fire door
      - [[52.0, 36.2], [94.0, 39.5]]       # corridor N, east of it
      - [[1.0, 6.0], [11.5, 16.0]]         # west hall, south
      - [[1.0, 24.0], [11.5, 35.0]]        # west hall, north
      - [[97.0, 4.0], [108.0, 14.0]]       # east hall, south
      - [[97.0, 26.0], [108.0, 36.0]]      # east hall, north
    pathways:                           # the four pathways, start to exit, as centre polylines [[x, y], ...]
      # pathway 1, south: corridor S along the south wall, 118.3 m
      - [[3.0, 3.0], [12.0, 2.15], [96.0, 2.15], [102.0, 2.15], [106.0, 17.0], [108.5, 20.0]]
      # pathway 2, corridor M1, past the atrium's south side, 113.5 m
      - [[3.0, 3.0], [10.0, 13.5], [96.0, 13.5], [101.0, 13.5], [108.5, 20.0]]
      # pathway 3, corridor M2, past the atrium's north side, 126.9 m
      - [[3.0, 3.0], [8.0, 8.0], [8.0, 24.0], [11.0, 26.5], [96.0, 26.5], [101.0, 26.5], [108.5, 20.0]]
      # pathway 4, north: up the west hall, corridor N along the north wall, 152.5 m
      - [[3.0, 3.0], [2.5, 5.0], [2.5, 36.0], [5.0, 37.9], [96.0, 37.9], [102.0, 37.9], [106.0, 23.0], [108.5, 20.0]]
    clear_width: 1.6                    # medium furniture never narrows a pathway below this
    blocks:                             # one per pathway, same order: the rectangle that high messiness fills to close it
      - [[20.0, 0.2], [21.5, 4.1]]         # pathway 1: corridor S at x 20-21.5, wall to wall
      - [[89.0, 11.9], [90.5, 15.1]]       # pathway 2: corridor M1 at x 89-90.5, wall to wall
      - [[80.0, 24.9], [81.5, 28.1]]       # pathway 3: corridor M2 at x 80-81.5, wall to wall
      - [[70.0, 35.9], [71.5, 39.8]]       # pathway 4: corridor N at x 70-71.5, wall to wall

messiness: zero  # zero | medium | high

# The UAV flies at a fixed height (the map is flattened around it).
uav: {height: 1.8, radius: 0.25}

# The rendered views (evacsim run --video/--frames, evacsim render): the image
# size, and per view its horizontal field of view (degrees), its distance and
# height (chase: behind and above the UAV; side: beside and above the pair;
# top: above the pair), its near and far planes (m), and the height above the
# person's floor beyond which faces seen from behind are not drawn (the
# ceiling, for the views from above). These are the defaults; `perception`
# is the size at which a vision or key-file person's view is rendered for the
# UAV detector.
render:
  width: 640
  height: 480
  perception: {width: 320, height: 240}  # the person's view as the UAV detector takes it
  fpv:   {fov_deg: 70.0, distance: 0.0, height: 0.0, near: 0.05, far: 150.0, cut: 1000.0}
  chase: {fov_deg: 70.0, distance: 3.5, height: 1.0, near: 0.05, far: 150.0, cut: 1000.0}
  side:  {fov_deg: 55.0, distance: 7.0, height: 6.0, near: 0.1, far: 200.0, cut: 2.4}
  top:   {fov_deg: 60.0, distance: 0.0, height: 28.0, near: 0.5, far: 200.0, cut: 2.4}

# The exit [x, y] (x to the east, y to the north, metres), 1.2 m inside the
# exit door in the east wall. The person is out when within 1 m of it.
goal: [108.5, 20.0]

# Start poses [x, y, yaw], yaw in radians (0 faces east). The UAV starts at
# rest 1.5 m ahead of the person, facing the same way.
start:
  human: [3.0, 3.0, 0.0]
  uav: [4.5, 3.0, 0.0]

guidance: {method: context}  # context | no-context

# The person follows only what their rendered 70-degree view shows: ten looks
# a second, each through the UAV detector (cone: the paper's geometric model;
# keys: a key file, human.keys_file, replayed). evacsim run --human overrides.
human: {model: vision, speed: 1.0, stop_distance: 1.0, scan_rate: 0.8, perception_rate: 10}

# dt and max_time in s; a run that has not reached the exit by max_time fails.
sim: {dt: 0.1, max_time: 600.0, seed: 1}
