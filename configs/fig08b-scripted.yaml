# Paper Fig. 8(b) run by the supervisor: two robots assemble two parts, scripted stand-ins with the
# durations of nets/fig08_cooperation.signals (robot 2 fetches slower). Robot 1's parts sensor goes off when it
# puts the second assembly down. Fig. 8(a) and 8(b) send the robots the same commands (`cellnet stats` on a
# record of each shows the same figures).
#   cellnet run configs/fig08b-scripted.yaml --until-idle
cell: fig08b
net: ../nets/fig08b_cooperation_parallel.yaml
devices:
  - name: arm1
    plugin: scripted
    params: {duration: 1.0, set.parts_available: 0.0, clear.parts_available: "PUT_DOWN#2"}
  - {name: arm2, plugin: scripted, params: {duration: 1.5, duration.FETCH: 2.5}}
world: {time_scale: 4}
