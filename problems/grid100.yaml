# Section IV-D of the paper: bounded suboptimality on a 100x100 grid, gamma
# swept from 0 to 30000 (Fig. 7).
name: grid100
environment:
  grid: {size: [100, 100], connectivity: 4}
  random_labels: {seed: 5, counts: {a: 1, b: 1, c: 1, d: 1, e: 1, h: 1, i: 1}}
  start: [0, 0]
formula: "F a & F (b & F c) & F (d & F e) & F h & (!i U h)"
lambda: 1.0
gamma: 15
