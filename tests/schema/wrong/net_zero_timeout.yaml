# A time-out must be positive.
places:
  - id: a
    action: {device: timer, command: wait, timeout: 0}
transitions: []
