# Hook Reach, task 3 (reference sim_domains/hook_reach/task2.yaml).
name: hook_reach_3
description: Pull the red box into reach with the hook, then put it on the rack beside the two boxes there.
objects: [table, rack, hook, blue_box, yellow_box, red_box, cyan_box]
skeleton:
  - pick(hook, table)
  - pull(red_box, hook)
  - place(hook, table)
  - pick(red_box, table)
  - place(red_box, rack)
initial_state:
  - free(hook)
  - free(red_box)
  - aligned(rack)
  - poslimit(rack)
  - inworkspace(rack)
  - inworkspace(hook)
  - beyondworkspace(red_box)
  - nonblocking(red_box, rack)
  - nonblocking(red_box, cyan_box)
  - on(rack, table)
  - on(hook, table)
  - on(yellow_box, rack)
  - on(blue_box, rack)
  - on(red_box, table)
  - on(cyan_box, table)
