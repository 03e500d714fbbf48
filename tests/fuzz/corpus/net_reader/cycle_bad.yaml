cycle: [not, a, name]
interface: {entry: [a], exit: [a]}
places: [a]
transitions: [{id: t, in: [a]}]
