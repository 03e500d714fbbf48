# A place mapping without its id.
places:
  - {tokens: 1}
transitions: []
