# A property is exactly one of never, always, reachable.
places: [a]
transitions: []
properties:
  - {name: p, never: a, reachable: a}
