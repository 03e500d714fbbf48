# The "Robot" macro place of Fig. 4(c) refined: the detailed path of Fig. 4(a) together with the dummy
# place of Fig. 4(b). The token that enters the macro place enters both `approach` and `operating`, and
# leaves from both `release` and `operating`, so the expanded net is Fig. 4(b).
net: pick_and_place
interface: {entry: [approach, operating], exit: [release, operating]}
places:
  - {id: operating, label: "Robot (operating)"}
  - id: approach
    label: Approach the part
    action: {device: arm, command: APPRO, params: {target: part, distance: "50"}}
  - id: grasp
    label: Grasp
    action: {device: hand, command: GRASP}
  - id: carry
    label: Carry to the place position
    action: {device: arm, command: MOVES, params: {target: place_position}}
  - id: release
    label: Release
    action: {device: hand, command: RELEASE}
transitions:
  - {id: approached, in: [approach], out: [grasp]}
  - {id: grasped, in: [grasp], out: [carry]}
  - {id: carried, in: [carry], out: [release]}
