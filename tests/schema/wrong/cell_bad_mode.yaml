# A device runs in_process or in a process of its own.
cell: modes
net: net.yaml
devices:
  - {name: timer, mode: sideways}
