# Example 1 with preferences that need memory, as an explicit WFSE: bread may come
# from the bakery, and ice cream from the corner shop -- but only one of the two
# substitutions may be used (state z0 -> z1 on either; z1 allows no more edits).
# Dropping the ice cream stays possible in both states.  Every state also has
# the zero-cost pass-through.  With the rule list of supermarket.yaml the plan
# would take both substitutions (J = 13 + 12 = 25); here it pays J = 28.
name: supermarket-once
environment:
  grid:
    size: [20, 20]
    connectivity: 4
    obstacles: [[3, 4], [4, 4], [5, 4], [6, 4], [7, 4], [10, 10], [10, 11], [10, 12], [11, 10], [12, 10]]
  labels:
    ice_cream_s: [[14, 15]]
    bread_bakery: [[2, 9]]
    ice_cream_shop: [[2, 11]]   # next to the bakery here
  start: [0, 0]
formula: "F bread_s & F ice_cream_s"
relaxations:
  wfse:
    states: [z0, z1]
    initial: z0
    final: [z0, z1]
    transitions:
      - {src: z0, dst: z1, from: bread_s, to: bread_bakery, cost: 5}
      - {src: z0, dst: z1, from: ice_cream_s, to: ice_cream_shop, cost: 7}
      - {src: z0, dst: z0, from: ice_cream_s, to: null, cost: 12}
      - {src: z1, dst: z1, from: ice_cream_s, to: null, cost: 12}
lambda: 1.0
