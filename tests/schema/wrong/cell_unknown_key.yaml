# A misspelt top-level key.
cell: keys
net: net.yaml
devcies: []
