# An arc to a place the net does not have: only cellnet check can know the names.
places: [a]
transitions:
  - {id: t, in: [a], out: [nowhere]}
