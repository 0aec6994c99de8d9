# Out-of-distribution scenes of Pick, for the ensemble's OOD figure (`stap_train uncertainty pick`): the same
# skill and arguments as train_pick, in initial states train_pick never produces. The evaluation draws them
# with tipping_probability 1, so every tippable box is tipped.
name: ood_pick
description: Pick a tipped box, a box stacked on another box, or a box beside or behind the robot base.
objects:
  - table
  - rack
  - blue_box
  - red_box
  - {name: yellow_box, variants: [yellow_box, null]}
  - {name: hook, variants: [hook, null]}
variants:
  - description: pick a tipped box
    skeleton: [pick(blue_box, table)]
    initial_state: [aligned(rack), poslimit(rack), on(rack, table), tippable(blue_box), on(blue_box, table),
                    inworkspace(blue_box), on(red_box, table), on(yellow_box, rack), on(hook, table)]
  - description: pick a box stacked on another box
    skeleton: [pick(blue_box, red_box)]
    initial_state: [aligned(rack), poslimit(rack), on(rack, table), on(red_box, table), inworkspace(red_box),
                    on(blue_box, red_box), on(yellow_box, table), on(hook, table)]
  - description: pick a box beside or behind the robot base
    skeleton: [pick(blue_box, table)]
    initial_state: [aligned(rack), poslimit(rack), on(rack, table), on(blue_box, table), inoodzone(blue_box),
                    on(red_box, table), on(yellow_box, table), on(hook, table)]
