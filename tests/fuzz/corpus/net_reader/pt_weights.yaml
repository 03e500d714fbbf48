semantics: pt
arbitration: random
places: [{id: a, tokens: 5}, b, {id: c, capacity: unbounded}]
transitions:
  - {id: t, in: [{place: a, weight: 2}], out: [{place: b, weight: 3}, c]}
  - {id: u, in: [b, c], out: [a, c]}
