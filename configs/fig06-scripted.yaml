# Task selection by the upper level (paper Fig. 6) on a live cell: the arm is a scripted stand-in (DRILL takes
# 2 s, DEBURR 3 s on the cell clock). The net waits at `selecting` until the upper level chooses a task:
#   cellnet run configs/fig06-scripted.yaml &
#   cellnet status fig06                      # choice at selecting: select_drilling select_deburring
#   cellnet choose fig06 select_deburring     # the arm deburrs, then the net waits for the next choice
#   kill %1                                   # or Ctrl-C: an orderly stop
cell: fig06
net: ../nets/fig06_task_selection.yaml
devices:
  - {name: arm, plugin: scripted, params: {duration.DRILL: 2.0, duration.DEBURR: 3.0, log_commands: true}}
