# The work flow of the carrying task (paper section 4.1, Fig. 13): a part is identified and grasped by the arm
# robot, loaded by the arm into the mobile robot (which attends the loading, holding still), carried to the
# depository by the mobile robot and unloaded there. `cellnet workflow nets/workflows/carrying.flow.yaml`
# makes its conceptual net: the steps are the action places of Fig. 14 (nets/carrying.yaml), Loading's start and
# end are shared transitions of the two robots, the loading zone is a mutex place. The detailed net then adds
# what the paper adds "at this point": the mobile robot's movement to the station, the end of task, alarms.
workflow: carrying_conceptual
machines:
  - {id: arm, device: arm, label: Arm robot}
  - {id: mobile, device: mobile, label: Mobile robot}
resources:
  - {id: loading_zone, label: "The loading zone at the station (shared workspace)"}
steps:
  - {id: identification, label: Identification, machine: arm, device: vision, command: IDENTIFY}
  - {id: grasp, label: Grasp, machine: arm, command: GRASP}
  - {id: loading, label: Loading, machine: arm, with: [mobile], command: LOAD, resources: [loading_zone]}
  - {id: to_depository, label: Movement to depository, machine: mobile, command: MOVE_TO}
  - {id: unloading, label: Unloading at the depository, machine: mobile, command: UNLOAD}
flows:
  - {id: task_start, label: Start command received, to: identification, permissive: [start]}
  - {id: part_identified, label: "Part present: grasp it", from: identification, to: grasp, permissive: [vision.parts_present]}
  - {id: no_part_left, label: "No part left: end of task", from: identification, inhibitive: [vision.parts_present]}
  - {id: start_loading, label: "Start loading (shared)", from: grasp, to: loading}
  - {id: end_loading, label: "Part loaded (shared)", from: loading, to: to_depository}
  - {id: arrived_at_depository, from: to_depository, to: unloading}
  - {id: part_delivered, label: Part delivered, from: unloading}
