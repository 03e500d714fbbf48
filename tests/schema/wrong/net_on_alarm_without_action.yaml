# Only an action place raises alarms.
places:
  - {id: a, on_alarm: net}
transitions: []
