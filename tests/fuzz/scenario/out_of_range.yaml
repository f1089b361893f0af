# phases[1].mu is outside [-10, 10]
agents: {count: 3}
time: {duration: 1}
phases:
  - {mu: 1, r: 4}
  - t_start: 0.5
    mu: 99
