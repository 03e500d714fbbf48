# An arbitration policy that does not exist.
arbitration: lottery
places: [a]
transitions: []
