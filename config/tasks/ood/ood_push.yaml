# Out-of-distribution scenes of Push, for the ensemble's OOD figure (`stap_train uncertainty push`): the same
# skill and arguments as train_push, in initial states train_push never produces. The evaluation draws them
# with tipping_probability 1, so every tippable box is tipped.
name: ood_push
description: Push a tipped box, a box stacked on another box, or a box beside or behind the robot base.
objects:
  - table
  - rack
  - hook
  - blue_box
  - red_box
  - {name: yellow_box, variants: [yellow_box, null]}
variants:
  - description: push a tipped box under the rack
    skeleton: [push(blue_box, hook, rack)]
    initial_state: [aligned(rack), poslimit(rack), beyondworkspace(rack), on(rack, table), inhand(hook),
                    tippable(blue_box), on(blue_box, table), inworkspace(blue_box), on(red_box, table),
                    on(yellow_box, rack)]
  - description: push a box stacked on another box
    skeleton: [push(blue_box, hook, rack)]
    initial_state: [aligned(rack), poslimit(rack), beyondworkspace(rack), on(rack, table), inhand(hook),
                    on(red_box, table), inworkspace(red_box), on(blue_box, red_box), on(yellow_box, table)]
  - description: push a box beside or behind the robot base
    skeleton: [push(blue_box, hook, rack)]
    initial_state: [aligned(rack), poslimit(rack), beyondworkspace(rack), on(rack, table), inhand(hook),
                    on(blue_box, table), inoodzone(blue_box), on(red_box, table), on(yellow_box, table)]
