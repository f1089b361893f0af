# 6-DOF vehicles in the communication study (issue 19, docs/study.md "6-DOF vs point mass"):
# scenarios/paper_table2.yaml (9 UAVs, Table 2 schedule A/B/C, 300 s) flown by the point mass and
# by the linearised 6-DOF aircraft under the robust servo controller, same seeds and initial
# conditions (a vehicle axis on one scenario), under the first study's loss x latency grid
# (reduced) and dead reckoning. Each run's reference is the same vehicle and seed with ideal links.
#   swarm sweep sweeps/vehicles_6dof.yaml --engine sim --out results/vehicles_6dof
# The nonlinear 6-DOF aircraft on a subset: sweeps/vehicles_nonlinear.yaml.
name: vehicles_6dof
scenario: ../scenarios/paper_table2.yaml
seeds: {first: 1, count: 5}
grids:
  - name: loss_latency
    axes:
      - {name: vehicle, field: vehicle.model, values: [pointmass, linear6dof]}
      - {name: loss, field: network.links.loss, values: [0, 0.3, 0.5, 0.7]}
      - {name: latency, field: network.links.latency, values: [0, 0.1, 0.2]}
  - name: dead_reckoning
    axes:
      - {name: vehicle, field: vehicle.model, values: [pointmass, linear6dof]}
      - {name: latency, field: network.links.latency, values: [0.1, 0.2, 0.5]}
      - {name: dead_reckoning, field: network.dead_reckoning, values: [true]}
