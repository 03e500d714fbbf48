# A cell names the net it runs.
cell: lonely
devices: []
