# Example 1 with the task given as an automaton instead of a formula: a HOA file,
# as Spot's `ltl2tl -D -M` or `tlplan automaton --format hoa` writes it.
name: supermarket-hoa
environment:
  grid:
    size: [20, 20]
    connectivity: 4
    obstacles: [[3, 4], [4, 4], [5, 4], [6, 4], [7, 4], [10, 10], [10, 11], [10, 12], [11, 10], [12, 10]]
  labels:
    ice_cream_s: [[14, 15]]
    bread_bakery: [[2, 9]]
    ice_cream_shop: [[9, 2]]
  start: [0, 0]
formula: {hoa: data/supermarket.hoa}
relaxations:
  - {from: bread_s, to: bread_bakery, cost: 5}
  - {from: ice_cream_s, to: ice_cream_shop, cost: 7}
  - {from: ice_cream_s, to: null, cost: 12}
lambda: 1.0
