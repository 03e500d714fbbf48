# The "Loading" macro place of Fig. 3 refined: the path of places from "Grasp" to "Return" (paper
# section 2). One token runs along the path, so while the macro place is marked exactly one of these
# places is. The robot and the machine (the external device) alternate on the path:
#   C1 Grasp (robot) -> C2 Insert into the chuck (robot) -> C3 Chuck (machine closes its jaws)
#   -> C4 Release (robot opens its hand) -> C5 Return (robot withdraws).
# Each command Cn is answered by the status Sn, the implicit gate done:PLACE of the next transition.
net: chuck_loading
interface: {entry: [grasp], exit: [returned]}
places:
  - id: grasp
    label: "Grasp (C1 / S1)"
    controller: robot
    action: {device: arm, command: GRASP, program: ../programs/grasp_part.prg, positions: ../programs/station.pos, params: {code: C1}, timeout: 15}
  - id: insert
    label: "Insert into the chuck (C2 / S2)"
    controller: robot
    action: {device: arm, command: MOVES, params: {target: chuck, code: C2}, timeout: 15}
  - id: chuck
    label: "Chuck the workpiece (C3 / S3)"
    controller: machine
    action: {device: lathe, command: CHUCK, params: {code: C3}, timeout: 5}
  - id: release
    label: "Release (C4 / S4)"
    controller: robot
    action: {device: hand, command: RELEASE, params: {code: C4}, timeout: 5}
  - id: return
    label: "Return (C5 / S5)"
    controller: robot
    action: {device: arm, command: DEPART, params: {distance: "150", code: C5}, timeout: 15}
  - {id: returned, label: Robot clear of the machine, controller: robot}
transitions:
  - {id: grasped, in: [grasp], out: [insert], controller: robot}
  - {id: inserted, in: [insert], out: [chuck], controller: robot}
  - {id: chucked, in: [chuck], out: [release], controller: machine}
  - {id: released, in: [release], out: [return], controller: robot}
  - {id: withdrawn, in: [return], out: [returned], controller: robot}
