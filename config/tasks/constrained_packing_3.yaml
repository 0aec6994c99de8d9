# Constrained Packing, task 3 (reference sim_domains/constrained_packing/task2.yaml).
name: constrained_packing_3
description: Put all four boxes on the rack.
objects: [table, rack, blue_box, yellow_box, red_box, cyan_box]
skeleton:
  - pick(red_box, table)
  - place(red_box, rack)
  - pick(yellow_box, table)
  - place(yellow_box, rack)
  - pick(cyan_box, table)
  - place(cyan_box, rack)
  - pick(blue_box, table)
  - place(blue_box, rack)
initial_state:
  - free(red_box)
  - free(yellow_box)
  - free(cyan_box)
  - free(blue_box)
  - aligned(rack)
  - poslimit(rack)
  - inworkspace(rack)
  - inworkspace(red_box)
  - inworkspace(yellow_box)
  - inworkspace(cyan_box)
  - inworkspace(blue_box)
  - on(rack, table)
  - on(red_box, table)
  - on(yellow_box, table)
  - on(cyan_box, table)
  - on(blue_box, table)
