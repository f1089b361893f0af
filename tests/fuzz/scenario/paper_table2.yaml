# Section IV.C of the paper (Table 2, Figs. 18-23): nine fixed-wing UAVs, each the paper's
# linearised 6-DOF aircraft (Eqs. 22-23 about straight and level flight at V_trim = 11.3 m/s)
# under the robust servo controller of Eqs. (29)-(31), guided by Eqs. (19)-(21):
#   A  0-100 s    double ring in the x-y plane (mu = 1, k = (0, 0, 1))
#   B  100-200 s  single ring in the x-y plane (mu = 0)
#   C  200-300 s  single ring in the y-z plane (k = (1, 0, 0))
# Airframe: plant/airframes/ultrastick25e.yaml (stand-in for the paper's unpublished UAV).
# Use --set vehicle.model=nonlinear6dof (or pointmass) for the comparison in docs/plant.md.
# Initial conditions as in paper_table2_pointmass.yaml; all aircraft start trimmed, heading +x.
name: paper_table2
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
  model: linear6dof
  airframe: ../plant/airframes/ultrastick25e.yaml
  trim_speed: 11.3
time:
  dt: 0.02          # control rate 50 Hz; the plant is integrated with RK4 sub-steps of 0.01 s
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
  max_speed_dev: 3.8   # V_max - V_trim = 15.1 - 11.3 m/s (Eqs. 32-34)
  min_separation: 2
network:
  sensing_radius: inf
