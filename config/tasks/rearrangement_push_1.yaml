# Rearrangement Push, task 1 (reference sim_domains/rearrangement_push/task0.yaml).
# The rack stands beyond the workspace at (0.82, 0): move the box, then push it under the rack.
name: rearrangement_push_1
description: Move the cyan box, then push it under the rack with the hook.
objects: [table, rack, hook, cyan_box]
skeleton:
  - pick(cyan_box, table)
  - place(cyan_box, table)
  - pick(hook, table)
  - push(cyan_box, hook, rack)
initial_state:
  - free(hook)
  - free(cyan_box)
  - aligned(rack)
  - poslimit(rack)
  - inworkspace(hook)
  - inworkspace(cyan_box)
  - beyondworkspace(rack)
  - nonblocking(rack, hook)
  - on(rack, table)
  - on(hook, table)
  - on(cyan_box, table)
