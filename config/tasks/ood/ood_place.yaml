# Out-of-distribution scenes of Place, for the ensemble's OOD figure (`stap_train uncertainty place`): the same
# skill and arguments as train_place, in initial states train_place never produces. The evaluation draws them
# with tipping_probability 1, so every tippable box is tipped.
name: ood_place
description: Place a held box among tipped and stacked boxes, on a rack beside the robot base, or on a box.
objects:
  - table
  - rack
  - blue_box
  - red_box
  - yellow_box
  - cyan_box
variants:
  - description: place a box on the table among a tipped box and a stacked pair
    skeleton: [place(blue_box, table)]
    initial_state: [aligned(rack), poslimit(rack), on(rack, table), inhand(blue_box), tippable(red_box),
                    on(red_box, table), inworkspace(red_box), on(yellow_box, table), on(cyan_box, yellow_box)]
  - description: place a box on the rack, the rack beside or behind the robot base
    skeleton: [place(blue_box, rack)]
    initial_state: [on(rack, table), inoodzone(rack), inhand(blue_box), on(red_box, table), on(yellow_box, table),
                    on(cyan_box, table)]
  - description: place a box on another box
    skeleton: [place(blue_box, red_box)]
    initial_state: [aligned(rack), poslimit(rack), on(rack, table), inhand(blue_box), on(red_box, table),
                    inworkspace(red_box), on(yellow_box, table), on(cyan_box, table)]
