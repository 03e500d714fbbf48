# Semantics is ce or pt.
semantics: colored
places: [a]
transitions: []
