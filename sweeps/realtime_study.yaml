# Realtime runs over DDS for the study's second edition (issue 19, docs/study.md "Realtime over
# DDS"): 9 point masses, Table 2 gains, a shortened schedule (A 0-40 s, B 40-100 s; C not flown)
# so that one run reaches the end of phase B in 100 s of wall time. Needs root: as the sweep has
# a transport-loss axis, every run is wrapped in its own lossy network namespace
# (scripts/lossy-netns.sh; p = 0 for the rows without real loss), so all rows are measured alike.
#   grid qos:   state topic BEST_EFFORT vs RELIABLE KEEP_LAST 8 x real UDP loss {0, 0.3}
#   grid model: the link model's emulated loss 0.3, latency 0.1 s, latency 0.2 s + dead
#               reckoning (no real loss): the same rows as sweeps/realtime_model_sim.yaml, whose
#               in-process runs (same seeds) are the model side of "realtime vs model"
# Realtime: not bit-reproducible; repeat the sweep into other --out directories for the spread:
#   /work/tools/exclusive env SWARM_NETNS_PREFIX=sf19-rt build/bin/swarm sweep \
#       sweeps/realtime_study.yaml --engine realtime --vendor cyclonedds --out DIR --jobs 4 \
#       --domain-base 209 --timeout 240 --no-progress
name: realtime_study
scenario: ../scenarios/paper_table2_pointmass.yaml
seeds: [1]
set:
  time.duration: 100
  phases[1].t_start: 40
  phases[2].t_start: 101
grids:
  - name: qos
    axes:
      - {name: qos, field: network.state_qos, values: [best_effort, reliable_8]}
      - {name: transport_loss, field: network.transport_loss, values: [0, 0.3]}
  - name: model_loss
    axes:
      - {name: loss, field: network.links.loss, values: [0.3]}
  - name: model_latency
    axes:
      - {name: latency, field: network.links.latency, values: [0.1]}
  - name: model_dead_reckoning
    axes:
      - {name: latency, field: network.links.latency, values: [0.2]}
      - {name: dead_reckoning, field: network.dead_reckoning, values: [true]}
