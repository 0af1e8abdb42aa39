# Table I, phi1: groceries, then fuel, then the bakery, in Liechtenstein.
name: city-phi1
environment:
  osm: {file: ../../shared/data/osm/liechtenstein.osm.pbf, network_type: drive}
  labels:
    groceries: {tags: {shop: supermarket}}
    fuel: {tags: {amenity: fuel}}
    bakery: {tags: {shop: bakery}}
  start: {point: [47.1410, 9.5209]}   # Vaduz, Staedtle
formula: "F (groceries & F (fuel & F bakery))"
lambda: 1.0
gamma: 27000
