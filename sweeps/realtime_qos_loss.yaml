# Realtime over DDS, issue 19 (docs/study.md "QoS under real loss, three loss values"): the
# state topic BEST_EFFORT vs RELIABLE KEEP_LAST 1 vs KEEP_LAST 8 at real UDP loss 0.1 / 0.3 / 0.5
# (scripts/lossy-netns.sh, one namespace per run), 9 point masses, Table 2 gains, A 0-40 s,
# B 40-100 s (as sweeps/realtime_study.yaml). Needs root. Realtime: not bit-reproducible; one
# repeat per --out directory (scripts/realtime-study.sh VENDOR REPEAT OUT_BASE realtime_qos_loss):
# 9 runs of 100 s, 4 at a time, about 5.5 min.
name: realtime_qos_loss
scenario: ../scenarios/paper_table2_pointmass.yaml
seeds: [1]
set:
  time.duration: 100
  phases[1].t_start: 40
  phases[2].t_start: 101
grids:
  - name: qos
    axes:
      - {name: qos, field: network.state_qos, values: [best_effort, reliable_1, reliable_8]}
      - {name: transport_loss, field: network.transport_loss, values: [0.1, 0.3, 0.5]}
