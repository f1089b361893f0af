time: {dt: 1e-300, duration: 10}
agents: {count: 100000}
phases:
  - {t_start: 0, mu: 1, r: 4}
