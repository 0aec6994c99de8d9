# Rearrangement Push, task 3 (reference sim_domains/rearrangement_push/task2.yaml; HEAD adds
# inoperationalzone(blue_box)).
name: rearrangement_push_3
description: Clear the red, yellow and cyan boxes out of the way, then push the blue box under the rack.
objects: [table, rack, hook, blue_box, yellow_box, red_box, cyan_box]
skeleton:
  - pick(red_box, table)
  - place(red_box, table)
  - pick(yellow_box, table)
  - place(yellow_box, table)
  - pick(cyan_box, table)
  - place(cyan_box, table)
  - pick(hook, table)
  - push(blue_box, hook, rack)
initial_state:
  - free(hook)
  - free(red_box)
  - free(cyan_box)
  - free(yellow_box)
  - free(blue_box)
  - aligned(rack)
  - poslimit(rack)
  - inworkspace(hook)
  - inworkspace(red_box)
  - inworkspace(yellow_box)
  - inoperationalzone(blue_box)
  - inobstructionzone(cyan_box)
  - beyondworkspace(rack)
  - infront(red_box, rack)
  - infront(cyan_box, rack)
  - infront(yellow_box, rack)
  - infront(blue_box, rack)
  - on(rack, table)
  - on(hook, table)
  - on(red_box, table)
  - on(cyan_box, table)
  - on(yellow_box, table)
  - on(blue_box, table)
