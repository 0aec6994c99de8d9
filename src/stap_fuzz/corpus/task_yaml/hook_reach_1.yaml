# Hook Reach, task 1 (reference sim_domains/hook_reach/task0.yaml, HEAD: with the rack).
# The box lies beyond the workspace: pull it in with the hook, put the hook down, pick the box.
name: hook_reach_1
description: Pull the blue box into reach with the hook, then pick it.
objects: [table, rack, hook, blue_box]
skeleton:
  - pick(hook, table)
  - pull(blue_box, hook)
  - place(hook, table)
  - pick(blue_box, table)
initial_state:
  - free(hook)
  - free(blue_box)
  - aligned(rack)
  - poslimit(rack)
  - inworkspace(rack)
  - inworkspace(hook)
  - beyondworkspace(blue_box)
  - nonblocking(blue_box, rack)
  - on(rack, table)
  - on(hook, table)
  - on(blue_box, table)
