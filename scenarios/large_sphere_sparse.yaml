# A large swarm at a lower neighbour density (issue 14): scenarios/large_sphere.yaml with the
# sphere radii and the start box widened so that each agent's interest set (sensing radius
# 10 m + the 10.64 m margin) holds about 10 peers at 100 agents instead of ~22: every
# agent then receives ~10 x 50 = 500 full-rate states per second, and 100 agents make
# ~50 000 deliveries per second in all, an estimate inside what 2 cores carried in the
# all-to-all bench (35 agents, ~60 000 per second); not shown at 100 agents, whose start (endpoint
# discovery) does not finish on this machine (docs/benchmarks.md). A sphere of radius 32.6 m has 13 350 m^2 of surface, 134 m^2
# per agent: neighbours ~11.6 m apart, ~2.3 within the sensing radius (`swarm check` prints
# the counts and the interest timing). Same gains and speed bound as large_sphere.yaml; the
# sphere forms within phase A (`swarm sim scenarios/large_sphere_sparse.yaml`: converged at
# t = 47.5 s, then at 64.5 s in phase B). For another N at the same density, scale the radii
# with sqrt(N / 100) (scripts/bench-dds.sh does, see docs/benchmarks.md).
#   A  0-60 s    sphere, r = 32.6 m
#   B  60-90 s   sphere, r = 38 m
name: large_sphere_sparse
seed: 1
agents:
  count: 100
  init:
    generator: uniform_box
    box_min: [-40, -40, -40]
    box_max: [40, 40, 40]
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
    r: 32.6
    c_r: 20
    l_r: 1.8
    c_h: 2
    c_e: 10
    l_e: 9
    k: [0, 0, 0]
    u_x: 11.3
  - name: B
    t_start: 60
    r: 38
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
