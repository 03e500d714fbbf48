# An action names its device and its command.
places:
  - id: a
    action: {device: timer}
transitions: []
