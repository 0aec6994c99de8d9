# Training distribution of Push (reference primitives/light/push.yaml): the hook in hand, the box in the
# workspace, the rack beyond it.
name: train_push
description: Push a box under the rack with the held hook.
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
    skeleton: [push(table_box_1, hook, rack)]
    initial_state: [aligned(rack), poslimit(rack), inworkspace(table_box_1), beyondworkspace(rack), on(rack, table),
                    on(table_box_1, table), on(table_box_2, table), on(table_box_3, table), on(table_box_4, table),
                    on(rack_box_1, rack), on(rack_box_2, rack), on(rack_box_3, rack), on(rack_box_4, rack),
                    inhand(hook)]
  - description: hook held by its handle, on the head side
    skeleton: [push(table_box_1, hook, rack)]
    initial_state: [upperhandlegrasp(hook), aligned(rack), poslimit(rack), inworkspace(table_box_1),
                    beyondworkspace(rack), on(rack, table),
                    on(table_box_1, table), on(table_box_2, table), on(table_box_3, table), on(table_box_4, table),
                    on(rack_box_1, rack), on(rack_box_2, rack), on(rack_box_3, rack), on(rack_box_4, rack),
                    inhand(hook)]
