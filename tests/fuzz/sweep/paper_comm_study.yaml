# The first communication study (issue 7, docs/study.md): the Table 2 schedule flown by 9 point
# masses (scenarios/paper_table2_pointmass.yaml: A double ring x-y 0-100 s, B ring x-y 100-200 s,
# C ring y-z 200-300 s), 5 seeds each, under
#   - Bernoulli loss 0-90 % x fixed latency 0-1 s            (sensing radius inf)
#   - sensing radius inf down to 3 m (below the ring spacing) (ideal links)
#   - dead reckoning off/on x latency 0-1 s                    (no loss)
# The reference of every run is the same seed with ideal communication (no loss, no latency,
# infinite sensing radius, no dead reckoning): its energy at each phase end is that phase's
# "potential minimum".
#   scripts/study.sh      (= swarm sweep sweeps/paper_comm_study.yaml --out results/study
#                            --engine sim, then scripts/plot_study.py)
name: paper_comm_study
scenario: ../scenarios/paper_table2_pointmass.yaml
seeds: {first: 1, count: 5}
set:
  time.dt: 0.02   # = 1 / network.state_rate_hz: the step at which --engine lockstep equals sim
grids:
  - name: loss_latency
    axes:
      - {name: loss, field: network.links.loss, values: [0, 0.1, 0.3, 0.5, 0.7, 0.9]}
      - {name: latency, field: network.links.latency, values: [0, 0.1, 0.2, 0.5, 1]}
  - name: sensing_radius
    axes:
      - {name: radius, field: network.sensing_radius, values: [.inf, 30, 20, 15, 10, 7, 5, 3]}
  - name: dead_reckoning
    axes:
      - {name: latency, field: network.links.latency, values: [0, 0.1, 0.2, 0.5, 1]}
      - {name: dead_reckoning, field: network.dead_reckoning, values: [false, true]}
