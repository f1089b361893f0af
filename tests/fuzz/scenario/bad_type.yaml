agents:
  count: ten
phases:
  - {mu: 1}
