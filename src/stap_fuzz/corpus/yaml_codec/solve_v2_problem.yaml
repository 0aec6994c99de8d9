stap::msg::SolveRequestV2
header:
  client_id: ""
  sequence_number: 0
task: ""
problem: hook_reach_tamp
goal: ""
skeleton:
  []
domain: ""
max_depth: 0
max_skeletons: 2
task_planning_timeout_s: 0
initial_state_source: INITIAL_STATE_SIMULATOR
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
method: ""
preset: ""
sample_budget: 0
seed: 0
timeout_s: 0
plan_only: false
open_loop: false
render_directory: ""
