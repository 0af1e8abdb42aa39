# Section IV-A of the paper ("TL planning"): a 20x20 grid, seven propositions
# placed at random, gamma = 15, start (0, 0).  No relaxation needed.
name: grid20
environment:
  grid: {size: [20, 20], connectivity: 4}
  random_labels: {seed: 1, counts: {a: 1, b: 1, c: 1, d: 1, e: 1, h: 1, i: 1}}
  start: [0, 0]
formula: "F a & F (b & F c) & F (d & F e) & F h & (!i U h)"
lambda: 1.0
gamma: 15
