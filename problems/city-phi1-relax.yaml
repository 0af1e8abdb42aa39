# Table I, phi1^relax: no fuel station is usable; a rest stop (a hotel) may stand in for fuel at penalty 5.
name: city-phi1-relax
environment:
  osm: {file: ../../shared/data/osm/liechtenstein.osm.pbf, network_type: drive}
  labels:
    groceries: {tags: {shop: supermarket}}
    rest: {tags: {tourism: hotel}}
    bakery: {tags: {shop: bakery}}
  start: {point: [47.1410, 9.5209]}   # Vaduz, Staedtle
formula: "F (groceries & F (fuel & F bakery))"
relaxations:
  - {from: fuel, to: rest, cost: 5}
lambda: 1.0
gamma: 27000
