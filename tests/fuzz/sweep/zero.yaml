# Zero impairment: range-dependent loss configured (so the link model is not ideal and impaired
# links go through the network engine) but starting at 4 km, far beyond any pair of agents.
# Its metrics and trajectory must equal those of the unimpaired run (range_loss_end = 0).
name: zero
scenario: ../../../scenarios/paper_table2_pointmass.yaml
seeds: [3]
set:
  time.dt: 0.02   # the agents' control period: the network engine equals the snapshot one
  time.duration: 20
  phases[1].t_start: 10
  phases[2].t_start: 16
  network.links.range_loss_start: 4000
axes:
  - {name: range_loss_end, field: network.links.range_loss_end, values: [0, 5000]}
