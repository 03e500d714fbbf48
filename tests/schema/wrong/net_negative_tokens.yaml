# A token count below zero.
places:
  - {id: a, tokens: -1}
transitions: []
