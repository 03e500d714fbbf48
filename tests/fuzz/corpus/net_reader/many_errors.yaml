places:
  - {id: p, tokens: 2}
  - {id: p}
  - {id: q, toknes: 1}
transitions:
  - {id: t, in: [p, {place: q, weight: 2}], out: [pp, p], permissive: ["bad gate"], inhibitive: ["place:zz"]}
  - {id: l, in: [x], subnet: foo}
