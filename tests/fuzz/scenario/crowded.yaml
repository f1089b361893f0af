# 50 agents 3 m apart cannot fit in a 4 m cube
agents:
  count: 50
  init: {box_min: [-2, -2, -2], box_max: [2, 2, 2], min_separation: 3}
time: {duration: 1}
phases:
  - {mu: 1}
