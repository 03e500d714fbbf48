interface: {entry: [a], exit: [b]}
places: [a, b]
transitions:
  - {id: u, in: [a], out: [b]}
