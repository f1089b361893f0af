time: {duration: 1}
phases:
  - {mu: 1}
  - {mu: 0}
