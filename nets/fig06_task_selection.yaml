# Fig. 6: basic structure of a macro net model with task selection (paper section 2). A decision place
# (`selecting`) has two output transitions in conflict; here the choice is not made by the net but by
# the upper-level controller: `arbitration: external` makes the engine wait until an operator or upper
# controller chooses `select_drilling` or `select_deburring`: `at T choose TRANSITION` in a signals script
# of `cellnet sim`, `cellnet choose CELL TRANSITION` on a live cell (`cellnet status` lists the pending
# choice; configs/fig06-scripted.yaml runs this net). Each selected task is one robot subtask; when it ends
# the robot is back at the decision place.
net: fig06_task_selection
arbitration: external
places:
  - {id: selecting, tokens: 1, label: "Robot idle, task to be selected", controller: robot}
  - id: drilling
    label: "Task A: drilling"
    controller: robot
    action: {device: arm, command: DRILL, program: programs/drill.prg, positions: programs/station.pos}
  - id: deburring
    label: "Task B: deburring"
    controller: robot
    action: {device: arm, command: DEBURR, program: programs/deburr.prg, positions: programs/station.pos}
transitions:
  - {id: select_drilling, label: Upper level selects task A, in: [selecting], out: [drilling], controller: robot}
  - {id: select_deburring, label: Upper level selects task B, in: [selecting], out: [deburring], controller: robot}
  - {id: drilling_done, in: [drilling], out: [selecting], controller: robot}
  - {id: deburring_done, in: [deburring], out: [selecting], controller: robot}
