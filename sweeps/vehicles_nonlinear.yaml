# The nonlinear 6-DOF aircraft on a subset of sweeps/vehicles_6dof.yaml (issue 19,
# docs/study.md "6-DOF vs point mass"): same scenario, grid points and seeds 1-3, so its rows sit
# beside the point-mass and linear 6-DOF rows of the same seed.
#   swarm sweep sweeps/vehicles_nonlinear.yaml --engine sim --out results/vehicles_nonlinear
name: vehicles_nonlinear
scenario: ../scenarios/paper_table2.yaml
seeds: {first: 1, count: 3}
set:
  vehicle.model: nonlinear6dof
grids:
  - name: loss_latency
    axes:
      - {name: loss, field: network.links.loss, values: [0, 0.3, 0.5]}
      - {name: latency, field: network.links.latency, values: [0, 0.1]}
  - name: dead_reckoning
    axes:
      - {name: latency, field: network.links.latency, values: [0.2]}
      - {name: dead_reckoning, field: network.dead_reckoning, values: [true]}
