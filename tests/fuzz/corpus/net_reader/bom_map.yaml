net: x
places: {}
