name: cp_step34
description: CP1's steps 3-4 - pick the red box and place it on the rack, which holds the cyan and the yellow box.
objects: [table, rack, yellow_box, red_box, cyan_box]
skeleton:
  - pick(red_box, table)
  - place(red_box, rack)
initial_state:
  - free(red_box)
  - aligned(rack)
  - poslimit(rack)
  - inworkspace(rack)
  - inworkspace(red_box)
  - on(rack, table)
  - on(cyan_box, rack)
  - on(yellow_box, rack)
  - on(red_box, table)
