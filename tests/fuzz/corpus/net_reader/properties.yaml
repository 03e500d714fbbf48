net: properties
semantics: ce
places:
  - {id: idle, tokens: 1}
  - busy
  - {id: free, tokens: 2, capacity: 2}
transitions:
  - {id: go, in: [idle, free], out: [busy]}
  - {id: back, in: [busy], out: [idle, free]}
properties:
  - {name: never_both, never: "idle and busy"}
  - {name: one_state, always: "idle + busy == 1 && free >= 1"}
  - {name: can_work, reachable: "enabled(back, go) or not (busy < 1)"}
  - name: nested
    never: "((idle or !busy) and (free != 2)) || false"
