# Paper Fig. 5 run by the supervisor: two motion units, each a scripted stand-in with its own dummy place in
# the net, assembling the three parts that wait at the feeder.
#   cellnet run configs/fig05-scripted.yaml --until-idle
cell: fig05
net: ../nets/fig05_two_motion_units.yaml
devices:
  - {name: unit1, plugin: scripted, params: {duration: 1.0}}
  - {name: unit2, plugin: scripted, params: {duration: 1.5}}
world: {time_scale: 4}
