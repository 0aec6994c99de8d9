# Hook Reach, task 2 (reference sim_domains/hook_reach/task1.yaml).
name: hook_reach_2
description: Pull the yellow box into reach with the hook, then put it on the rack.
objects: [table, rack, hook, blue_box, yellow_box]
skeleton:
  - pick(hook, table)
  - pull(yellow_box, hook)
  - place(hook, table)
  - pick(yellow_box, table)
  - place(yellow_box, rack)
initial_state:
  - free(hook)
  - free(yellow_box)
  - free(blue_box)
  - aligned(rack)
  - poslimit(rack)
  - inworkspace(rack)
  - inworkspace(hook)
  - beyondworkspace(yellow_box)
  - nonblocking(yellow_box, rack)
  - nonblocking(yellow_box, blue_box)
  - on(rack, table)
  - on(hook, table)
  - on(yellow_box, table)
  - on(blue_box, table)
