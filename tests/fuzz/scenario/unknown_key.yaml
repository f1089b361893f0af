# typo: sensing_radus
agents: {count: 3}
time: {duration: 1}
network:
  sensing_radus: 10
phases:
  - {mu: 1}
