# A cell's name becomes a file name: letters, digits, '_' and '-'.
cell: my cell!
net: net.yaml
