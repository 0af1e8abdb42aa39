# A GraphML street graph (as osmnx's save_graphml or networkx writes it; x = lon,
# y = lat): 150 nodes.  Labels by node attribute (`tags`), by position (`point`)
# and by id; the start by position.
name: village-graphml
environment:
  graphml: {file: data/village.graphml, weight: length}
  labels:
    coffee: {tags: {amenity: cafe}}
    market: {point: [47.1082, 9.5131]}
    post: [120]
  start: {point: [47.1000, 9.5000]}
formula: "F coffee & F (market & F post)"
lambda: 1.0
