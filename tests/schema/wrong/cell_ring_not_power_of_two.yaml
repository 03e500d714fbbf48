# The trace ring holds a power of two of events.
cell: ring
net: net.yaml
trace: {ring_events: 100}
