# Table I, phi3: a long errand list, and no hotel before the bakery.
name: city-phi3
environment:
  osm: {file: ../../shared/data/osm/liechtenstein.osm.pbf, network_type: drive}
  labels:
    groceries: {tags: {shop: supermarket}}
    fuel: {tags: {amenity: fuel}}
    bakery: {tags: {shop: bakery}}
    lunch: {tags: {amenity: restaurant}}
    coffee: {tags: {amenity: cafe}}
    breakfast: {tags: {amenity: fast_food}}
    bookstore: {tags: {shop: books}}
    rest: {tags: {tourism: hotel}}
  start: {point: [47.1410, 9.5209]}   # Vaduz, Staedtle
formula: "F lunch & F (groceries & F coffee) & F bakery & F (fuel & F (breakfast & F bookstore)) & (!rest U bakery)"
lambda: 1.0
gamma: 2000
