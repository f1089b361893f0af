scenario: ../../../scenarios/paper_table2_pointmass.yaml
seeds: [1]
axes:
  - name: loss
    field: network.links.loss
    values: 0.5
