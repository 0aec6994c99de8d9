# Constrained Packing, task 2 (reference sim_domains/constrained_packing/task1.yaml).
name: constrained_packing_2
description: Put the yellow, cyan and blue boxes on the rack.
objects: [table, rack, blue_box, yellow_box, cyan_box]
skeleton:
  - pick(yellow_box, table)
  - place(yellow_box, rack)
  - pick(cyan_box, table)
  - place(cyan_box, rack)
  - pick(blue_box, table)
  - place(blue_box, rack)
initial_state:
  - free(yellow_box)
  - free(cyan_box)
  - free(blue_box)
  - aligned(rack)
  - poslimit(rack)
  - inworkspace(rack)
  - inworkspace(yellow_box)
  - inworkspace(cyan_box)
  - inworkspace(blue_box)
  - on(rack, table)
  - on(yellow_box, table)
  - on(cyan_box, table)
  - on(blue_box, table)
