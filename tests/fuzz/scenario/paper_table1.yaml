# Section III of the paper: 10 point-mass agents, Table 1.
#   A  0-50 s    double ring in the y-z plane (mu = 2 > mu_c = 0.5: supercritical pitchfork)
#   B  50-100 s  single ring in the y-z plane (mu = -1, r = 6)
#   C  100-150 s single ring in the x-y plane (k = (0, 0, 1))
# Initial conditions (the paper says only "random"): positions uniform in a 10 m cube centred on
# the formation origin, so agents start on both sides of the unstable d = 0 shell (r = 4 m) and
# phase A splits them between the two stable rings (about 2.2 and 5.8 m). The cube size sets the
# split (seeds 1-20, docs/paper-notes.md): a 12 m cube left the inner ring empty for 3 of seeds
# 1-8; this 10 m cube for 1 of 20 (seed 8); an 8 m cube never, but put 6 or 7 agents inside for 6
# of 20, and an inner ring of 6 or more at about 2.6 m does not stay planar (one agent settles
# about 2.2 m off the plane). Agents start at least 2 m apart so the first repulsion (at most
# C_r/L_r exp(-2) = 1.35 m/s per pair) stays inside the paper's 5 m/s limit; every agent starts
# with the formation's velocity u_c.
name: paper_table1
seed: 1
agents:
  count: 10
  init:
    generator: uniform_box
    box_min: [-5, -5, -5]
    box_max: [5, 5, 5]
    velocity: [1, 0, 0]
    min_separation: 2
vehicle:
  model: pointmass
time:
  dt: 0.01
  duration: 150
  output_interval: 0.1
phases:
  - name: A
    t_start: 0
    mu: 2
    r: 4
    c_r: 10
    l_r: 1
    c_h: 1
    c_e: 1.5
    l_e: 1.5
    k: [1, 0, 0]
    u_x: 1
  - name: B
    t_start: 50
    mu: -1
    r: 6
  - name: C
    t_start: 100
    k: [0, 0, 1]
perturbation:
  enabled: true
  amplitude: 1.0e-3
constraints:
  max_speed_dev: 5     # "maximum speed of 5"
  min_separation: 1    # "minimum separation distance of 1"
network:
  sensing_radius: inf  # "communicate freely with each other"
