# The robotic action of paper Fig. 2 (detailed form) run by the supervisor: the arm is a scripted stand-in
# (its move takes 2 s), the timer plugin serves the timed waiting place, and a scripted sensor sees a part
# after 1 s. The world runs 4 times faster than real time.
#   cellnet run configs/fig02b-scripted.yaml --until-idle
cell: fig02b
net: ../nets/fig02b_robotic_action.yaml
devices:
  - {name: arm, plugin: scripted, params: {duration.MOVE: 2.0}}
  - {name: timer, plugin: timer}
  - {name: sensor, plugin: scripted, params: {set.part_present: 1.0}}
autostart: true
world: {time_scale: 4}
