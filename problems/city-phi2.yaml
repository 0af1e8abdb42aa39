# Table I, phi2: lunch, groceries or coffee, and the bakery; or fuel, then breakfast, then a bookstore.
name: city-phi2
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
  start: {point: [47.1410, 9.5209]}   # Vaduz, Staedtle
formula: "(F lunch & F (groceries | coffee) & F bakery) | (F fuel & F (breakfast & F bookstore))"
lambda: 1.0
gamma: 500
