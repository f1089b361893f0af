# The measured side of the loss theory (issue 19, docs/study.md "A theory for loss"): Table 2
# point masses (the threshold scans' schedule, A 0-100 s, B 100-200 s, C 200-300 s), Bernoulli
# loss 0.20-0.80 in steps of 0.04, seeds 1-20, in-process (deterministic): the fraction of seeds
# whose phase B converged at each loss, beside scripts/loss_theory.py's P(last frame holds).
#   swarm sweep sweeps/loss_scan.yaml --engine sim --out results/loss_scan --jobs 2   (340 runs)
name: loss_scan
scenario: ../scenarios/paper_table2_pointmass.yaml
seeds: {first: 1, count: 20}
grids:
  - name: loss
    axes:
      - name: loss
        field: network.links.loss
        values: [0.2, 0.24, 0.28, 0.32, 0.36, 0.4, 0.44, 0.48, 0.52, 0.56, 0.6, 0.64, 0.68,
                 0.72, 0.76, 0.8]
