places:
  - &a {id: x}
  - *a
transitions: []
