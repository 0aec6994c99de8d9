name: cp_step4
description: CP1's last step alone - place the red box on the rack, which holds the cyan and the yellow box.
objects: [table, rack, yellow_box, red_box, cyan_box]
skeleton:
  - place(red_box, rack)
initial_state:
  - aligned(rack)
  - poslimit(rack)
  - inworkspace(rack)
  - on(rack, table)
  - on(cyan_box, rack)
  - on(yellow_box, rack)
  - inhand(red_box)
