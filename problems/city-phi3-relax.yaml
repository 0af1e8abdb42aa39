# Table I, phi3^relax: no bakery and no cafe; the mall may stand in for the bakery (5), lunch for coffee (3).
name: city-phi3-relax
environment:
  osm: {file: ../../shared/data/osm/liechtenstein.osm.pbf, network_type: drive}
  labels:
    groceries: {tags: {shop: supermarket}}
    fuel: {tags: {amenity: fuel}}
    lunch: {tags: {amenity: restaurant}}
    breakfast: {tags: {amenity: fast_food}}
    bookstore: {tags: {shop: books}}
    rest: {tags: {tourism: hotel}}
    mall: {tags: {shop: mall}}
  start: {point: [47.1410, 9.5209]}   # Vaduz, Staedtle
formula: "F lunch & F (groceries & F coffee) & F bakery & F (fuel & F (breakfast & F bookstore)) & (!rest U bakery)"
relaxations:
  - {from: bakery, to: mall, cost: 5}
  - {from: coffee, to: lunch, cost: 3}
lambda: 1.0
gamma: 2000
