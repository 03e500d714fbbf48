# Paper Fig. 7 against devices: the sorting robot picks each part, the vision plugin inspects it (INSPECT:
# the part's edges against the nominal 60 x 30 mm, raising vision.part_ok), and the net's conflict sends it
# to the good or the reject bin. The camera is a folder of frames (a good part, a part 16 mm short, a good
# part, then again from the first); the arm is a scripted stand-in whose part sensor sees three parts.
#   cellnet run configs/fig07-vision.yaml --until-idle
cell: fig07
net: ../nets/fig07_task_selection_val.yaml
devices:
  - name: arm
    plugin: scripted
    params: {duration.PICK: 1.0, duration.PLACE: 1.0, set.part_waiting: 0.0, clear.part_waiting: "PICK#3"}
  - name: vision
    plugin: vision
    params: {source: "dir:fig07-frames", camera.px_per_mm: 1, camera.origin_x_px: 0, camera.origin_y_px: 0,
             inspect.length_mm: 60, inspect.width_mm: 30, inspect.tolerance_mm: 3, identify_s: 0.2}
autostart: true
world: {time_scale: 4}
