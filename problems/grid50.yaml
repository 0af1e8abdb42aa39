# Section IV-B of the paper: a 50x50 grid, visit five locations in any order;
# the paper picks gamma = 4 from a sweep (Fig. 3).  Also the base of the
# environment-size study (Fig. 6b), which resizes the grid.
name: grid50
environment:
  grid: {size: [50, 50], connectivity: 4}
  random_labels: {seed: 3, counts: {a: 1, b: 1, c: 1, d: 1, e: 1}}
  start: [0, 0]
formula: "F a & F b & F c & F d & F e"
lambda: 1.0
gamma: 4
