name: dup
agents: {count: 3}
time:
  dt: 0.01
  dt: 0.02
phases:
  - {t_start: 0, mu: 1, r: 4}
