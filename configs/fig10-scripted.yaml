# Paper Fig. 10 run by the supervisor: the lathe and the mill hand each part over through `place:` gates only
# (permissive and inhibitive gate arcs), scripted stand-ins with the durations of
# nets/fig10_gate_synchronization.signals. The lathe's raw-part sensor goes off when it starts the third
# turning, so three parts are turned, handed over and milled.
#   cellnet run configs/fig10-scripted.yaml --until-idle
cell: fig10
net: ../nets/fig10_gate_synchronization.yaml
devices:
  - name: lathe
    plugin: scripted
    params: {duration.TURN: 5.0, duration.UNCHUCK: 0.5, set.raw_part: 0.0, clear.raw_part: "TURN#3"}
  - {name: mill, plugin: scripted, params: {duration.CLAMP: 0.8, duration.MILL: 3.0}}
world: {time_scale: 10}
