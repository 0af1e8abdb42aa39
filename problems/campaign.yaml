# An example campaign (docs/batch.md): the grid problems, each solved with every
# heuristic, the paper's at three gammas; grid50-random also on other label draws.
#   tlplan batch problems/campaign.yaml -o results.csv
name: grids
problems: [grid20.yaml, grid20-relax.yaml, "grid50*.yaml", grid100.yaml]
heuristics: [admissible, zero, paper]
gammas: [4, 10, 15]          # for the paper heuristic only
time_limit: 60               # seconds of search per cell
cells:                       # more cells, each in full: other random_labels seeds
  - {problem: grid50-random.yaml, heuristic: admissible, seed: 2}
  - {problem: grid50-random.yaml, heuristic: paper, gamma: 4, seed: 2}
