# Bursty (Gilbert-Elliott) vs Bernoulli loss at equal mean loss (issue 19, docs/study.md):
# Table 2 point-mass schedule, seeds 1-5, in-process engine. GE chain per link and per sample:
# bad state drops every sample (ge_loss_bad 1), good state none (ge_loss_good 0); mean burst
# length L samples (ge_p_bad_to_good = 1/L; 50 Hz: L = 2, 5, 25 is 0.04, 0.1, 0.5 s) and
# ge_p_good_to_bad = m / (1 - m) / L, so the stationary loss is m (0.3, 0.5) as for Bernoulli.
#   swarm sweep sweeps/bursty_loss.yaml --engine sim --out results/bursty_loss
name: bursty_loss
scenario: ../scenarios/paper_table2_pointmass.yaml
seeds: {first: 1, count: 5}
set:
  time.dt: 0.02
grids:
  - name: bernoulli
    axes:
      - {name: loss, field: network.links.loss, values: [0.3, 0.5]}
  - name: ge_m0.3_L2
    axes:
      - {name: gilbert_elliott, field: network.links.gilbert_elliott, values: [true]}
      - {name: ge_loss_bad, field: network.links.ge_loss_bad, values: [1]}
      - {name: ge_p_good_to_bad, field: network.links.ge_p_good_to_bad, values: [0.2142857143]}
      - {name: ge_p_bad_to_good, field: network.links.ge_p_bad_to_good, values: [0.5]}
  - name: ge_m0.3_L5
    axes:
      - {name: gilbert_elliott, field: network.links.gilbert_elliott, values: [true]}
      - {name: ge_loss_bad, field: network.links.ge_loss_bad, values: [1]}
      - {name: ge_p_good_to_bad, field: network.links.ge_p_good_to_bad, values: [0.08571428571]}
      - {name: ge_p_bad_to_good, field: network.links.ge_p_bad_to_good, values: [0.2]}
  - name: ge_m0.3_L25
    axes:
      - {name: gilbert_elliott, field: network.links.gilbert_elliott, values: [true]}
      - {name: ge_loss_bad, field: network.links.ge_loss_bad, values: [1]}
      - {name: ge_p_good_to_bad, field: network.links.ge_p_good_to_bad, values: [0.01714285714]}
      - {name: ge_p_bad_to_good, field: network.links.ge_p_bad_to_good, values: [0.04]}
  - name: ge_m0.5_L2
    axes:
      - {name: gilbert_elliott, field: network.links.gilbert_elliott, values: [true]}
      - {name: ge_loss_bad, field: network.links.ge_loss_bad, values: [1]}
      - {name: ge_p_good_to_bad, field: network.links.ge_p_good_to_bad, values: [0.5]}
      - {name: ge_p_bad_to_good, field: network.links.ge_p_bad_to_good, values: [0.5]}
  - name: ge_m0.5_L5
    axes:
      - {name: gilbert_elliott, field: network.links.gilbert_elliott, values: [true]}
      - {name: ge_loss_bad, field: network.links.ge_loss_bad, values: [1]}
      - {name: ge_p_good_to_bad, field: network.links.ge_p_good_to_bad, values: [0.2]}
      - {name: ge_p_bad_to_good, field: network.links.ge_p_bad_to_good, values: [0.2]}
  - name: ge_m0.5_L25
    axes:
      - {name: gilbert_elliott, field: network.links.gilbert_elliott, values: [true]}
      - {name: ge_loss_bad, field: network.links.ge_loss_bad, values: [1]}
      - {name: ge_p_good_to_bad, field: network.links.ge_p_good_to_bad, values: [0.04]}
      - {name: ge_p_bad_to_good, field: network.links.ge_p_bad_to_good, values: [0.04]}
