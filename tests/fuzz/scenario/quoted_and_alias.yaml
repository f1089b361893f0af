#set agents.count=5
#set phases[1].mu=-0.5
base: &p {mu: 1, r: 4}
time: {dt: "0.01", duration: 1e-300}
phases:
  - *p
  - {t_start: 1, <<: *p}
  ? [a, b]
  : 3
