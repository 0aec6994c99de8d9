# Constrained Packing, task 1 (reference sim_domains/constrained_packing/task0.yaml).
name: constrained_packing_1
description: Put the yellow and the red box on the rack, which already holds the cyan box.
objects: [table, rack, yellow_box, red_box, cyan_box]
skeleton:
  - pick(yellow_box, table)
  - place(yellow_box, rack)
  - pick(red_box, table)
  - place(red_box, rack)
initial_state:
  - free(yellow_box)
  - free(red_box)
  - aligned(rack)
  - poslimit(rack)
  - inworkspace(rack)
  - inworkspace(yellow_box)
  - inworkspace(red_box)
  - on(rack, table)
  - on(cyan_box, rack)
  - on(yellow_box, table)
  - on(red_box, table)
