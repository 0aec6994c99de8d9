# Training distribution of Pick (reference primitives/light/pick.yaml).
# Eight box slots draw from the four boxes; each scene has between the required number (the skeleton's
# box, if any) and four boxes. The rack has poslimit but no zone, so each scene puts it at one of its two
# reference positions (in the workspace, or beyond it), chosen uniformly.
name: train_pick
description: Pick a box, or the hook, from the table among up to four boxes on the table and the rack.
groups:
  boxes: {members: [blue_box, red_box, yellow_box, cyan_box], nulls: 8}
objects:
  - table
  - rack
  - {name: hook, variants: [hook, null]}
  - {name: table_box_1, group: boxes}
  - {name: table_box_2, group: boxes}
  - {name: table_box_3, group: boxes}
  - {name: table_box_4, group: boxes}
  - {name: rack_box_1, group: boxes}
  - {name: rack_box_2, group: boxes}
  - {name: rack_box_3, group: boxes}
  - {name: rack_box_4, group: boxes}
variants:
  - description: pick a box
    skeleton: [pick(table_box_1, table)]
    initial_state: [aligned(rack), poslimit(rack), on(rack, table), on(hook, table),
                    on(table_box_1, table), on(table_box_2, table), on(table_box_3, table), on(table_box_4, table),
                    on(rack_box_1, rack), on(rack_box_2, rack), on(rack_box_3, rack), on(rack_box_4, rack)]
  - description: pick the hook
    skeleton: [pick(hook, table)]
    initial_state: [aligned(rack), poslimit(rack), on(rack, table), on(hook, table),
                    on(table_box_1, table), on(table_box_2, table), on(table_box_3, table), on(table_box_4, table),
                    on(rack_box_1, rack), on(rack_box_2, rack), on(rack_box_3, rack), on(rack_box_4, rack)]
