# journal_sync is every, batch or a mapping.
cell: sync
net: net.yaml
journal_sync: sometimes
