# Section IV-C of the paper ("Randomized locations", Fig. 6a): the 50x50 task
# with one to four cells of each label, placed at random; the study varies the seed.
name: grid50-random
environment:
  grid: {size: [50, 50], connectivity: 4}
  random_labels: {seed: 3, counts: {a: [1, 4], b: [1, 4], c: [1, 4], d: [1, 4], e: [1, 4]}}
  start: [0, 0]
formula: "F a & F b & F c & F d & F e"
lambda: 1.0
gamma: 4
