# Table I's phi1 as the fastest route: travel time from osmnx's speed rules (maxspeed tags, per-highway defaults).
name: city-phi1-fastest
environment:
  osm: {file: ../../shared/data/osm/liechtenstein.osm.pbf, network_type: drive, weight: travel_time}
  labels:
    groceries: {tags: {shop: supermarket}}
    fuel: {tags: {amenity: fuel}}
    bakery: {tags: {shop: bakery}}
  start: {point: [47.1410, 9.5209]}   # Vaduz, Staedtle
formula: "F (groceries & F (fuel & F bakery))"
lambda: 1.0
