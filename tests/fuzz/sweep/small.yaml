# The integration tests' sweep: 2 x 2 axes (loss, latency) x 2 seeds on a shortened Table 2
# point-mass schedule (phases A 0-10 s, B 10-16 s, C 16-20 s).
name: small
scenario: ../../../scenarios/paper_table2_pointmass.yaml
seeds: [1, 2]
set:
  time.duration: 20
  phases[1].t_start: 10
  phases[2].t_start: 16
axes:
  - {name: loss, field: network.links.loss, values: [0, 0.3]}
  - {name: latency, field: network.links.latency, values: [0, 0.2]}
