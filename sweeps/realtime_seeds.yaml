# Realtime over DDS, issue 19 (docs/study.md "Realtime vs model over seeds"): the rows of
# sweeps/realtime_study.yaml that compare realtime with the in-process model
# (sweeps/realtime_model_sim.yaml, seeds 1-5), on seeds 2 and 3 (realtime_study.yaml flies seed 1):
# no impairment, the link model's loss 0.3, latency 0.1 s, latency 0.2 s + dead reckoning, and
# real UDP loss 0.3 (BEST_EFFORT). Needs root (the transport-loss axis wraps every run in a
# namespace). 10 runs of 100 s, 4 at a time, about 5.5 min
# (scripts/realtime-study.sh VENDOR REPEAT OUT_BASE realtime_seeds).
name: realtime_seeds
scenario: ../scenarios/paper_table2_pointmass.yaml
seeds: [2, 3]
set:
  time.duration: 100
  phases[1].t_start: 40
  phases[2].t_start: 101
grids:
  - name: qos
    axes:
      - {name: qos, field: network.state_qos, values: [best_effort]}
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
