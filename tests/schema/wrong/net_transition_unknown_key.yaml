# `inputs` is spelt `in`.
places: [a, b]
transitions:
  - {id: t, inputs: [a], out: [b]}
