/**:
  parameters:
    {}
sim_server:
  parameters:
    simulation:
      time_step: 0.0083333333333333332
      solver_iterations: 20
      gravity: -9.8000000000000007
      friction_object: 0.5
      friction_table: 1
      friction_robot: 0.5
      world_erp: 0.20000000000000001
      world_cfm: 9.9999999999999995e-07
      contact_soft_erp: 0.20000000000000001
      contact_soft_cfm: 1.0000000000000001e-05
      surface_layer: 0.001
      max_correcting_velocity: 1
      max_contacts_per_pair: 8
      auto_disable_linear: 0.0050000000000000001
      auto_disable_angular: 0.02
      auto_disable_samples: 5
      auto_disable_steps: 20
      space: simple
      skip_sleeping_pairs: false
      hand_speed: 1
      joint_speed: 2.5
      drag_speed: 0.5
      drag_stiffness: 150
      drag_damping: 35
      finger_close_speed: 0.10000000000000001
      finger_open_speed: 0.29999999999999999
      collision_links:
        - 5
        - 6
        - 7
      pre_pose_height: 0.40000000000000002
      hook_drag_height: 0.029999999999999999
      min_pad_clearance: 0.002
      ik_position_tolerance: 0.001
      ik_orientation_tolerance: 0.01
      path_check_resolution: 0.02
      free_space_planner: ompl
      transit_max_checks: 200000
      transit_time_limit: 5
      jam_force: 500
      jam_depth: 0.01
      guard_force: 5
      settle_linear: 0.0050000000000000001
      settle_angular: 0.050000000000000003
      settle_steps: 3
      settle_timeout: 3
      reset_settle_timeout: 1
      workspace_x_min: 0.40000000000000002
      workspace_radius: 0.69999999999999996
      aabb_epsilon: 0.050000000000000003
      min_pull_distance: 0.01
      min_push_distance: 0.01
      moved_distance: 0.050000000000000003
      moved_angle: 0.087266462599716474
      upright_cos: 0.98999999999999999
      grasp_normal_cos: 0.97999999999999998
      place_release_distance: 0.050000000000000003
      workspace_precheck: true
      pull_push_allow_collisions: false
      box_sizes: head
    tasks_dir: ""
motion_server:
  parameters:
    planner:
      planner: RRTConnect
      time_limit: 1
      max_checks: 0
      range: 1
      goal_bias: 0.050000000000000003
      resolution: 0.0050000000000000001
      try_straight_line: true
      simplify: true
      ik_attempts: 8
      max_goal_configurations: 4
      ik_position_tolerance: 0.0001
      ik_orientation_tolerance: 0.001
      deterministic: true
      seed: 0
      velocity_scale: 1
      acceleration_scale: 1
    safety_margin: 0.01
    max_time_limit: 30
    max_objects: 32
    max_samples: 100000
skill_server:
  parameters:
    library_directory: models
    uncertainty: none
    scod_cache: ""
    max_batch: 100000
    max_top_k: 100
    max_steps: 16
    num_threads: 2
    shuffle_other_objects: false
planner_server:
  parameters:
    skills: in_process
    library_directory: models
    uncertainty: none
    scod_cache: ""
    skill_service: skills
    skill_call_timeout_s: 30
    num_threads: 2
    max_batch: 16384
    planners_dir: ""
    default_timeout_s: 60
    max_timeout_s: 600
    max_sample_budget: 100000000
    max_steps: 16
executive:
  parameters:
    sim_service: sim
    planner_service: planner
    sim_call_timeout_s: 60
    plan_timeout_s: 60
    max_timeout_s: 600
    max_sample_budget: 100000000
    queue_capacity: 4
    tasks_dir: ""
    task_planner_service: task_planner
    task_planning_call_timeout_s: 120
    pddl_dir: ""
    perception_service: perception
    perception_camera: synthetic
    perception_noise: true
    perception_call_timeout_s: 30
task_planner_server:
  parameters:
    pddl_dir: ""
    default_max_depth: 4
    max_depth_limit: 8
    default_timeout_s: 10
    max_deadline_s: 60
    max_skeletons_limit: 1000
    max_text_bytes: 1048576
