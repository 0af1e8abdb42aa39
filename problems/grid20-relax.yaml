# Section IV-A of the paper ("Relaxation"): the same task, but b and e occur
# nowhere.  Preferences: b may be replaced by k (penalty 3) or j (5), and the
# visit to e may be dropped (2).
name: grid20-relax
environment:
  grid: {size: [20, 20], connectivity: 4}
  random_labels: {seed: 1, counts: {a: 1, c: 1, d: 1, h: 1, i: 1, k: 1, j: 1}}
  start: [0, 0]
formula: "F a & F (b & F c) & F (d & F e) & F h & (!i U h)"
relaxations:
  - {from: b, to: k, cost: 3}
  - {from: b, to: j, cost: 5}
  - {from: e, to: null, cost: 2}
lambda: 1.0
gamma: 15
