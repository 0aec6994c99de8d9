# Training distribution of Place (reference primitives/light/place.yaml). The object to place starts in
# the gripper (inhand), with a grasp drawn as the reference's Inhand sampler does.
name: train_place
description: Place a held box on the table or the rack, or a held hook on the table.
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
  - probability: 0.333
    description: place a box on the table
    skeleton: [place(table_box_1, table)]
    initial_state: [aligned(rack), poslimit(rack), on(rack, table), on(hook, table),
                    on(table_box_2, table), on(table_box_3, table), on(table_box_4, table),
                    on(rack_box_1, rack), on(rack_box_2, rack), on(rack_box_3, rack), on(rack_box_4, rack),
                    inhand(table_box_1)]
  - probability: 0.333
    description: place a box on the rack
    skeleton: [place(rack_box_1, rack)]
    initial_state: [aligned(rack), poslimit(rack), on(rack, table), on(hook, table),
                    on(table_box_1, table), on(table_box_2, table), on(table_box_3, table), on(table_box_4, table),
                    on(rack_box_2, rack), on(rack_box_3, rack), on(rack_box_4, rack),
                    inhand(rack_box_1)]
  - probability: 0.167
    description: place the hook on the table (any grasp)
    skeleton: [place(hook, table)]
    initial_state: [aligned(rack), poslimit(rack), on(rack, table),
                    on(table_box_1, table), on(table_box_2, table), on(table_box_3, table), on(table_box_4, table),
                    on(rack_box_1, rack), on(rack_box_2, rack), on(rack_box_3, rack), on(rack_box_4, rack),
                    inhand(hook)]
  - probability: 0.167
    description: place the hook on the table, held by the tail of its handle
    skeleton: [place(hook, table)]
    initial_state: [handlegrasp(hook), aligned(rack), poslimit(rack), on(rack, table),
                    on(table_box_1, table), on(table_box_2, table), on(table_box_3, table), on(table_box_4, table),
                    on(rack_box_1, rack), on(rack_box_2, rack), on(rack_box_3, rack), on(rack_box_4, rack),
                    inhand(hook)]
