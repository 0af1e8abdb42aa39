# Section IV-B/C of the paper: a 50x50 grid, visit five locations in any order;
# the paper picks gamma = 4 from a sweep (Fig. 3).  Randomised: 1 to 4 of each label (Fig. 6a).
name: grid50
environment:
  grid: {size: [50, 50], connectivity: 4}
  random_labels: {seed: 3, counts: {a: [1, 4], b: [1, 4], c: [1, 4], d: [1, 4], e: [1, 4]}}
  start: [0, 0]
formula: "F a & F b & F c & F d & F e"
lambda: 1.0
gamma: 4
