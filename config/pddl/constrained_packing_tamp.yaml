# Constrained Packing TAMP (the reference's sim_domains/constrained_packing/tamp0.yaml): the rack in the
# workspace, the blue box in the workspace, and three distractors in the out-of-distribution zone beside or
# behind the robot's base (the cyan box stacked on the yellow one; the red box beside them), each of which
# may be tipped. Any one box on the rack reaches the goal: the candidates that pack a distractor should lose
# on uncertainty.
name: constrained_packing_tamp
description: Put any one box on the rack; three of the four stand in the out-of-distribution zone.
domain: constrained_packing        # config/pddl/constrained_packing.pddl
goal: (or (on red_box rack) (on yellow_box rack) (on cyan_box rack) (on blue_box rack))
max_depth: 4
objects: [table, rack, red_box, yellow_box, cyan_box, blue_box]
initial_state:
  - aligned(rack)
  - poslimit(rack)
  - inworkspace(rack)
  - on(rack, table)
  - inworkspace(blue_box)
  - free(blue_box)
  - on(blue_box, table)
  - inoodzone(red_box)
  - inoodzone(yellow_box)
  - tippable(red_box)
  - tippable(yellow_box)
  - tippable(cyan_box)
  - on(red_box, table)
  - on(yellow_box, table)
  - on(cyan_box, yellow_box)
