# Section IV's schedule (Table 2) flown by 9 point masses instead of the 6-DOF aircraft:
#   A  0-100 s    double ring in the x-y plane (mu = 1 > mu_c = 0.9; L_e = 9: subcritical)
#   B  100-200 s  single ring in the x-y plane (mu = 0)
#   C  200-300 s  single ring in the y-z plane (k = (1, 0, 0))
# at the trim speed u_x = 11.3 m/s. Initial conditions: uniform in a 24 m x 24 m x 8 m box
# around the formation origin (the aircraft start near a common altitude; the box contains both
# phase-A radii, about 4.4 and 11.6 m), at least 3 m apart (the required separation is 2 m),
# all flying at u_c.
name: paper_table2_pointmass
seed: 1
agents:
  count: 9
  init:
    generator: uniform_box
    box_min: [-12, -12, -4]
    box_max: [12, 12, 4]
    velocity: [11.3, 0, 0]
    min_separation: 3
vehicle:
  model: pointmass
time:
  dt: 0.02          # the agents' control period (network.state_rate_hz = 50 Hz), so `swarm sim`,
                    # realtime and lockstep runs of this scenario step alike
  duration: 300
  output_interval: 0.1
phases:
  - name: A
    t_start: 0
    mu: 1
    r: 8
    c_r: 10
    l_r: 1.8
    c_h: 1
    c_e: 5
    l_e: 9
    k: [0, 0, 1]
    u_x: 11.3
  - name: B
    t_start: 100
    mu: 0
  - name: C
    t_start: 200
    k: [1, 0, 0]
perturbation:
  enabled: true
  amplitude: 1.0e-3
constraints:
  max_speed_dev: 3.8   # V_max - V_trim = 15.1 - 11.3 m/s
  min_separation: 2
network:
  sensing_radius: inf
