name: d
scenario: s.yaml
scenario: t.yaml
seeds: [1, 2]
axes:
  - {field: network.links.loss, values: [0, 0.1]}
