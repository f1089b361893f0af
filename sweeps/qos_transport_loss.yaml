# BEST_EFFORT vs RELIABLE state topic under real UDP loss (issue 19, first look; docs/study.md):
#   swarm sweep sweeps/qos_transport_loss.yaml --engine realtime --out DIR   (root: namespaces)
# 4 point masses, 8 s of phase A, both vendors, 30 % datagram loss, seeds 1-2; each run's
# reference is the lossless BEST_EFFORT run of the same vendor and seed.
name: qos_transport_loss
scenario: ../scenarios/paper_table2_pointmass.yaml
seeds: [1, 2]
set:
  agents.count: 4
  time.duration: 8
  phases[1].t_start: 8
  phases[2].t_start: 9
axes:
  - {name: vendor, field: vendor, values: [cyclonedds, fastdds]}
  - {name: qos, field: network.state_qos, values: [best_effort, reliable_1, reliable_8]}
  - {name: transport_loss, field: network.transport_loss, values: [0.3]}
