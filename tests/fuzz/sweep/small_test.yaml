# A small sweep to try the tool (a few seconds with --engine sim): 2 x 2 axes x 2 seeds on a
# shortened Table 2 point-mass schedule.
#   swarm sweep sweeps/small_test.yaml --out results/small --engine sim
name: small_test
scenario: ../scenarios/paper_table2_pointmass.yaml
seeds: [1, 2]
set:
  time.duration: 60
  phases[1].t_start: 30
  phases[2].t_start: 45
axes:
  - {name: loss, field: network.links.loss, values: [0, 0.5]}
  - {name: latency, field: network.links.latency, values: [0, 0.5]}
