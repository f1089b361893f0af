# --engine lockstep must give the numbers of --engine sim (issue 5/7): 2 runs (ideal, and 30 %
# loss with 200 ms latency) of the Table 2 point mass, 16 s with the B switch at 8 s, dt = the
# agents' control period.
name: lockstep
scenario: ../../../scenarios/paper_table2_pointmass.yaml
seeds: [7]
vendor: cyclonedds
set:
  time.dt: 0.02
  time.duration: 16
  phases[1].t_start: 8
  phases[2].t_start: 16
axes:
  - {name: loss, field: network.links.loss, values: [0, 0.3]}
  - {name: latency, field: network.links.latency, values: [0.2]}
