name: cp_step234
description: CP1's steps 2-4 - place the yellow box, pick the red box and place it on the rack with the cyan box.
objects: [table, rack, yellow_box, red_box, cyan_box]
skeleton:
  - place(yellow_box, rack)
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
  - inhand(yellow_box)
  - on(red_box, table)
