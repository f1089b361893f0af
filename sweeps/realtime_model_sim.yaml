# The model side of "realtime vs model" (issue 19, docs/study.md): the rows of the grids model_*
# of sweeps/realtime_study.yaml (same scenario, shortened schedule and seed) run with the
# in-process engine, plus fixed latencies of one and two control periods (0.02, 0.04 s) and the
# emulated latencies plus one period (0.12 s; 0.22 s with dead reckoning), which test how far the
# realtime scheduling explains the gap: in realtime a state arrives just after its sender's step,
# so the link model's delay starts a little later and the state is used one period later than in
# the in-process engine. Seeds 1-5: seed 1 is the one flown in realtime.
#   swarm sweep sweeps/realtime_model_sim.yaml --engine sim --out results/realtime_model_sim
name: realtime_model_sim
scenario: ../scenarios/paper_table2_pointmass.yaml
seeds: {first: 1, count: 5}
set:
  time.duration: 100
  phases[1].t_start: 40
  phases[2].t_start: 101
grids:
  - name: model_loss
    axes:
      - {name: loss, field: network.links.loss, values: [0.3]}
  - name: model_latency
    axes:
      - {name: latency, field: network.links.latency, values: [0.02, 0.04, 0.1, 0.12]}
  - name: model_dead_reckoning
    axes:
      - {name: latency, field: network.links.latency, values: [0.2, 0.22]}
      - {name: dead_reckoning, field: network.dead_reckoning, values: [true]}
