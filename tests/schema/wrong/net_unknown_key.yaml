# A misspelt top-level key.
places: [a]
transitions: []
placez: [b]
