agents: {count: 3
phases:
  - {mu: 1}
