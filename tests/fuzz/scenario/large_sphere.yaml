# A large swarm with a finite sensing radius (issue 14): 100 point masses form a sphere
# (k = 0) of radius r = 22 m, then switch to a wider sphere. The paper's single ring holds at
# most 14 agents at its spacing; a sphere of radius 22 m has 6100 m^2 of surface, about 61 m^2
# per agent, so neighbours sit about 8 m apart and the 10 m sensing radius sees ~5-6 of them
# (`swarm check scenarios/large_sphere.yaml` prints the count and the interest timing).
# The steering gains are doubled from Table 2 (C_h 2, C_e 10, C_r 20) so that the sphere forms
# within the first phase from a 50 m box; max_speed_dev doubles with them.
#   A  0-60 s    sphere, r = 22 m
#   B  60-90 s   sphere, r = 26 m
name: large_sphere
seed: 1
agents:
  count: 100
  init:
    generator: uniform_box
    box_min: [-25, -25, -25]
    box_max: [25, 25, 25]
    velocity: [11.3, 0, 0]
    min_separation: 3
vehicle:
  model: pointmass
time:
  dt: 0.02
  duration: 90
  output_interval: 0.5
phases:
  - name: A
    t_start: 0
    mu: 0
    r: 22
    c_r: 20
    l_r: 1.8
    c_h: 2
    c_e: 10
    l_e: 9
    k: [0, 0, 0]
    u_x: 11.3
  - name: B
    t_start: 60
    r: 26
perturbation:
  enabled: true
  amplitude: 1.0e-3
constraints:
  max_speed_dev: 7.6
  min_separation: 2
network:
  sensing_radius: 10
  interest:
    enabled: true
