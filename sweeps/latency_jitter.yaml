# Latency jitter at a fixed mean latency (issue 19, docs/study.md): Table 2 point-mass schedule,
# seeds 1-5, in-process engine. Latency of a sample = max(0, latency + J): uniform J in [0, j]
# (mean j/2), normal J ~ N(0, j^2) (mean 0 before the clip at 0), exponential J with mean j; the
# fixed part is set so that the mean is 0.06 s (no dead reckoning; every seed converges at a
# fixed 0.06 s) or 0.3 s (with dead reckoning).
#   swarm sweep sweeps/latency_jitter.yaml --engine sim --out results/latency_jitter
name: latency_jitter
scenario: ../scenarios/paper_table2_pointmass.yaml
seeds: {first: 1, count: 5}
set:
  time.dt: 0.02
grids:
  - name: fixed_m006
    axes:
      - {name: latency, field: network.links.latency, values: [0.06]}
  - name: uniform_m006_j0.02
    axes:
      - {name: latency, field: network.links.latency, values: [0.05]}
      - {name: jitter, field: network.links.jitter, values: [0.02]}
      - {name: jitter_distribution, field: network.links.jitter_distribution, values: [uniform]}
  - name: normal_m006_j0.02
    axes:
      - {name: latency, field: network.links.latency, values: [0.06]}
      - {name: jitter, field: network.links.jitter, values: [0.02]}
      - {name: jitter_distribution, field: network.links.jitter_distribution, values: [normal]}
  - name: exponential_m006_j0.02
    axes:
      - {name: latency, field: network.links.latency, values: [0.04]}
      - {name: jitter, field: network.links.jitter, values: [0.02]}
      - {name: jitter_distribution, field: network.links.jitter_distribution, values: [exponential]}
  - name: uniform_m006_j0.04
    axes:
      - {name: latency, field: network.links.latency, values: [0.04]}
      - {name: jitter, field: network.links.jitter, values: [0.04]}
      - {name: jitter_distribution, field: network.links.jitter_distribution, values: [uniform]}
  - name: normal_m006_j0.04
    axes:
      - {name: latency, field: network.links.latency, values: [0.06]}
      - {name: jitter, field: network.links.jitter, values: [0.04]}
      - {name: jitter_distribution, field: network.links.jitter_distribution, values: [normal]}
  - name: exponential_m006_j0.04
    axes:
      - {name: latency, field: network.links.latency, values: [0.02]}
      - {name: jitter, field: network.links.jitter, values: [0.04]}
      - {name: jitter_distribution, field: network.links.jitter_distribution, values: [exponential]}
  - name: uniform_m006_j0.06
    axes:
      - {name: latency, field: network.links.latency, values: [0.03]}
      - {name: jitter, field: network.links.jitter, values: [0.06]}
      - {name: jitter_distribution, field: network.links.jitter_distribution, values: [uniform]}
  - name: normal_m006_j0.06
    axes:
      - {name: latency, field: network.links.latency, values: [0.06]}
      - {name: jitter, field: network.links.jitter, values: [0.06]}
      - {name: jitter_distribution, field: network.links.jitter_distribution, values: [normal]}
  - name: exponential_m006_j0.06
    axes:
      - {name: latency, field: network.links.latency, values: [0]}
      - {name: jitter, field: network.links.jitter, values: [0.06]}
      - {name: jitter_distribution, field: network.links.jitter_distribution, values: [exponential]}
  - name: fixed_m03_dr
    axes:
      - {name: latency, field: network.links.latency, values: [0.3]}
      - {name: dead_reckoning, field: network.dead_reckoning, values: [true]}
  - name: uniform_m03_dr_j0.1
    axes:
      - {name: latency, field: network.links.latency, values: [0.25]}
      - {name: jitter, field: network.links.jitter, values: [0.1]}
      - {name: jitter_distribution, field: network.links.jitter_distribution, values: [uniform]}
      - {name: dead_reckoning, field: network.dead_reckoning, values: [true]}
  - name: normal_m03_dr_j0.1
    axes:
      - {name: latency, field: network.links.latency, values: [0.3]}
      - {name: jitter, field: network.links.jitter, values: [0.1]}
      - {name: jitter_distribution, field: network.links.jitter_distribution, values: [normal]}
      - {name: dead_reckoning, field: network.dead_reckoning, values: [true]}
  - name: exponential_m03_dr_j0.1
    axes:
      - {name: latency, field: network.links.latency, values: [0.2]}
      - {name: jitter, field: network.links.jitter, values: [0.1]}
      - {name: jitter_distribution, field: network.links.jitter_distribution, values: [exponential]}
      - {name: dead_reckoning, field: network.dead_reckoning, values: [true]}
  - name: uniform_m03_dr_j0.2
    axes:
      - {name: latency, field: network.links.latency, values: [0.2]}
      - {name: jitter, field: network.links.jitter, values: [0.2]}
      - {name: jitter_distribution, field: network.links.jitter_distribution, values: [uniform]}
      - {name: dead_reckoning, field: network.dead_reckoning, values: [true]}
  - name: normal_m03_dr_j0.2
    axes:
      - {name: latency, field: network.links.latency, values: [0.3]}
      - {name: jitter, field: network.links.jitter, values: [0.2]}
      - {name: jitter_distribution, field: network.links.jitter_distribution, values: [normal]}
      - {name: dead_reckoning, field: network.dead_reckoning, values: [true]}
  - name: exponential_m03_dr_j0.2
    axes:
      - {name: latency, field: network.links.latency, values: [0.1]}
      - {name: jitter, field: network.links.jitter, values: [0.2]}
      - {name: jitter_distribution, field: network.links.jitter_distribution, values: [exponential]}
      - {name: dead_reckoning, field: network.dead_reckoning, values: [true]}
  - name: uniform_m03_dr_j0.3
    axes:
      - {name: latency, field: network.links.latency, values: [0.15]}
      - {name: jitter, field: network.links.jitter, values: [0.3]}
      - {name: jitter_distribution, field: network.links.jitter_distribution, values: [uniform]}
      - {name: dead_reckoning, field: network.dead_reckoning, values: [true]}
  - name: normal_m03_dr_j0.3
    axes:
      - {name: latency, field: network.links.latency, values: [0.3]}
      - {name: jitter, field: network.links.jitter, values: [0.3]}
      - {name: jitter_distribution, field: network.links.jitter_distribution, values: [normal]}
      - {name: dead_reckoning, field: network.dead_reckoning, values: [true]}
  - name: exponential_m03_dr_j0.3
    axes:
      - {name: latency, field: network.links.latency, values: [0]}
      - {name: jitter, field: network.links.jitter, values: [0.3]}
      - {name: jitter_distribution, field: network.links.jitter_distribution, values: [exponential]}
      - {name: dead_reckoning, field: network.dead_reckoning, values: [true]}
reference:
  set: {network.links.jitter_distribution: uniform}   # irrelevant at jitter 0
