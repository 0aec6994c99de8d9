# Out-of-distribution scenes of Pull, for the ensemble's OOD figure (`stap_train uncertainty pull`): the same
# skill and arguments as train_pull, in initial states train_pull never produces. The evaluation draws them
# with tipping_probability 1, so every tippable box is tipped.
name: ood_pull
description: Pull a tipped box, a box stacked on another box, or a box beside or behind the robot base.
objects:
  - table
  - rack
  - hook
  - blue_box
  - red_box
  - {name: yellow_box, variants: [yellow_box, null]}
variants:
  - description: pull a tipped box from beyond the workspace
    skeleton: [pull(blue_box, hook)]
    initial_state: [aligned(rack), poslimit(rack), on(rack, table), inhand(hook), tippable(blue_box),
                    on(blue_box, table), beyondworkspace(blue_box), on(red_box, table), on(yellow_box, rack)]
  - description: pull a box stacked on another box beyond the workspace
    skeleton: [pull(blue_box, hook)]
    initial_state: [aligned(rack), poslimit(rack), on(rack, table), inhand(hook), on(red_box, table),
                    beyondworkspace(red_box), on(blue_box, red_box), on(yellow_box, table)]
  - description: pull a box beside or behind the robot base
    skeleton: [pull(blue_box, hook)]
    initial_state: [aligned(rack), poslimit(rack), on(rack, table), inhand(hook), on(blue_box, table),
                    inoodzone(blue_box), on(red_box, table), on(yellow_box, table)]
