arbitration: {policy: external}
places: [{id: s, tokens: 1}, l, r]
transitions: [{id: a, in: [s], out: [l]}, {id: b, in: [s], out: [r]}]
