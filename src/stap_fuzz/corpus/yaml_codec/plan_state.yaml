stap::msg::PlanRequest
header:
  client_id: ""
  sequence_number: 0
initial_state:
  stamp_ns: 1797942892896163805
  sequence_number: 0
  end_effector:
    name: ""
    kind: end_effector
    position:
      x: 0.48392895049963247
      y: -0.22854430328436517
      z: 0.39997197865002815
    axis_angle:
      x: -3.1184958068224242
      y: 0.37969209609128962
      z: -3.0017029290249171e-06
    box_size:
      x: 0
      y: 0
      z: 0
    head_length: 0
    handle_length: 0
    handle_y: 0
  objects:
    - name: table
      kind: table
      position:
        x: 0.29999999999999999
        y: 0
        z: -0.025000000000000001
      axis_angle:
        x: 0
        y: 0
        z: 0
      box_size:
        x: 0
        y: 0
        z: 0
      head_length: 0
      handle_length: 0
      handle_y: 0
    - name: rack
      kind: rack
      position:
        x: 0.44847808454760313
        y: -0.32847126016117129
        z: 0.15898034608263056
      axis_angle:
        x: 9.2582892871258182e-07
        y: 1.3642129173963726e-06
        z: 1.5818203581351196
      box_size:
        x: 0.22
        y: 0.32000000000000001
        z: 0.16
      head_length: 0
      handle_length: 0
      handle_y: 0
    - name: hook
      kind: hook
      position:
        x: 0.58230012051688296
        y: 0.16436786999550579
        z: 0.018934531407554359
      axis_angle:
        x: -0.00011282162074823078
        y: 0.00085777633598454182
        z: -2.9898071377836661
      box_size:
        x: 0
        y: 0
        z: 0
      head_length: 0.20000000000000001
      handle_length: 0.38
      handle_y: -1
    - name: blue_box
      kind: box
      position:
        x: 0.73809167673854548
        y: 0.41187838311757957
        z: 0.051980697592995215
      axis_angle:
        x: -2.0294831924989083e-07
        y: 1.3425557994164871e-06
        z: 1.6559786169671087
      box_size:
        x: 0.050000000000000003
        y: 0.050000000000000003
        z: 0.106
      head_length: 0
      handle_length: 0
      handle_y: 0
initial_snapshot:
  state:
    stamp_ns: 0
    sequence_number: 0
    end_effector:
      name: ""
      kind: ""
      position:
        x: 0
        y: 0
        z: 0
      axis_angle:
        x: 0
        y: 0
        z: 0
      box_size:
        x: 0
        y: 0
        z: 0
      head_length: 0
      handle_length: 0
      handle_y: 0
    objects:
      []
  arm_joints:
    - 0
    - 0
    - 0
    - 0
    - 0
    - 0
    - 0
  gripper_opening: 0
  held_object: ""
  grasp_transform:
    position:
      x: 0
      y: 0
      z: 0
    orientation:
      x: 0
      y: 0
      z: 0
      w: 0
skeleton:
  - skill: pick
    arguments:
      - hook
      - table
    action:
      - 0.10000000000000001
      - -0.20000000000000001
      - 0.29999999999999999
      - 0
  - skill: pull
    arguments:
      - blue_box
      - hook
    action:
      - 0.10000000000000001
      - -0.20000000000000001
      - 0.29999999999999999
      - 0
  - skill: place
    arguments:
      - hook
      - table
    action:
      - 0.10000000000000001
      - -0.20000000000000001
      - 0.29999999999999999
      - 0
  - skill: pick
    arguments:
      - blue_box
      - table
    action:
      - 0.10000000000000001
      - -0.20000000000000001
      - 0.29999999999999999
      - 0
method: policy_cem
preset: cpu
sample_budget: 64
seed: 5
timeout_s: 0
