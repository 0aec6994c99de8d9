# Training distribution of Pull (reference primitives/light/pull.yaml): the hook in hand, the box to pull
# beyond the workspace.
name: train_pull
description: Pull a box from beyond the workspace with the held hook.
groups:
  boxes: {members: [blue_box, red_box, yellow_box, cyan_box], nulls: 7}
objects:
  - table
  - rack
  - hook
  - {name: table_box_1, group: boxes}
  - {name: table_box_2, group: boxes}
  - {name: table_box_3, group: boxes}
  - {name: table_box_4, group: boxes}
  - {name: rack_box_1, group: boxes}
  - {name: rack_box_2, group: boxes}
  - {name: rack_box_3, group: boxes}
  - {name: rack_box_4, group: boxes}
variants:
  - description: any hook grasp
    skeleton: [pull(table_box_1, hook)]
    initial_state: [aligned(rack), poslimit(rack), beyondworkspace(table_box_1), on(rack, table),
                    on(table_box_1, table), on(table_box_2, table), on(table_box_3, table), on(table_box_4, table),
                    on(rack_box_1, rack), on(rack_box_2, rack), on(rack_box_3, rack), on(rack_box_4, rack),
                    inhand(hook)]
  - description: hook held by the tail of its handle
    skeleton: [pull(table_box_1, hook)]
    initial_state: [handlegrasp(hook), aligned(rack), poslimit(rack), beyondworkspace(table_box_1), on(rack, table),
                    on(table_box_1, table), on(table_box_2, table), on(table_box_3, table), on(table_box_4, table),
                    on(rack_box_1, rack), on(rack_box_2, rack), on(rack_box_3, rack), on(rack_box_4, rack),
                    inhand(hook)]
