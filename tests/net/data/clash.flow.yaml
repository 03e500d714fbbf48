# A step named like a machine's idle place: the net refuses it where the step is written.
machines: [{id: arm}]
steps:
  - {id: pick, machine: arm}
  - {id: arm_idle, machine: arm}
flows:
  - {from: pick, to: arm_idle}
