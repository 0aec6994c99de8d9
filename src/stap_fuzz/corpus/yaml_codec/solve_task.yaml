stap::msg::SolveRequest
header:
  client_id: ""
  sequence_number: 0
task: hook_reach_1
skeleton:
  []
snapshot:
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
method: policy_cem
preset: ""
sample_budget: 0
seed: 2
timeout_s: 0
plan_only: false
open_loop: false
render_directory: ""
