# Rearrangement Push, task 2 (reference sim_domains/rearrangement_push/task1.yaml).
name: rearrangement_push_2
description: Clear the red and cyan boxes out of the way, then push the yellow box under the rack.
objects: [table, rack, hook, yellow_box, red_box, cyan_box]
skeleton:
  - pick(red_box, table)
  - place(red_box, table)
  - pick(cyan_box, table)
  - place(cyan_box, table)
  - pick(hook, table)
  - push(yellow_box, hook, rack)
initial_state:
  - free(hook)
  - free(red_box)
  - free(cyan_box)
  - free(yellow_box)
  - aligned(rack)
  - poslimit(rack)
  - inworkspace(hook)
  - inworkspace(red_box)
  - inoperationalzone(yellow_box)
  - inobstructionzone(cyan_box)
  - beyondworkspace(rack)
  - infront(red_box, rack)
  - infront(cyan_box, rack)
  - infront(yellow_box, rack)
  - on(rack, table)
  - on(hook, table)
  - on(cyan_box, table)
  - on(red_box, table)
  - on(yellow_box, table)
