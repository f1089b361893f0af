phases:
  - {t_start: 0, mu: 1, r: 4}
---
phases:
  - {t_start: 0, mu: 2, r: 5}
