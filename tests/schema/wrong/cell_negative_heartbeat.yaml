# Limits are positive.
cell: limits
net: net.yaml
limits: {heartbeat_s: -1}
