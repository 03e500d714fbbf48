net: demo
places:
  - {id: ready, tokens: 1}
  - id: act
    action: {device: arm, command: MOVE}
  - id: sub
    subnet: s.yaml
transitions:
  - {id: t1, in: [ready], out: [act], permissive: [start]}
  - {id: t2, in: [act], out: [sub]}
  - {id: t3, in: [sub], out: [ready]}
