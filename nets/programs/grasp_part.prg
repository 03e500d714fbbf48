# Sequence program: grasp the part that vision identified. `part` is computed on-line from the shared
# variable part_pose (the vision result) relative to the taught `table` frame (station.pos).
SPEED 100
APPRO part 50        # point to point to 50 mm above the part, wrist turned along its long edge
SPEED 40
MOVES part           # straight down onto it
GRASP 20             # close on it; the grip force rises (up to 20 N) until nothing slips
DEPARTS 80           # straight up with the part
