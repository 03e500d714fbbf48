# A shared variable has a mutex place or a writer, not both.
places: [m]
transitions: []
variables:
  - {name: pose, doubles: 3, mutex: m, writer: vision}
