# Short point-mass scenario for the `swarm analyze` test: 9 agents, a double ring (phase A) then
# a single ring (phase B), 12 s.
name: analyze_short
seed: 3
agents:
  count: 9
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
  duration: 12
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
    t_start: 6
    mu: -1
    r: 6
