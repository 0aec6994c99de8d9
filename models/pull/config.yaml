sac:
  actor_hidden_sizes:
    - 256
    - 256
  critic_hidden_sizes:
    - 256
    - 256
  num_critics: 2
  log_std_min: -5
  log_std_max: 2
  init_gain: 1
  actor_learning_rate: 0.0001
  critic_learning_rate: 0.0001
  temperature_learning_rate: 0.0001
  adam_beta1: 0.90000000000000002
  adam_beta2: 0.999
  adam_epsilon: 1e-08
  initial_temperature: 0.10000000000000001
  target_entropy: -4
  max_grad_norm: 0
  batch_size: 256
  replay_capacity: 200000
  warmup_episodes: 1000
  train_steps: 150000
  eval_every: 5000
  eval_episodes: 200
  checkpoint_every: 10000
  log_every: 500
  shuffle_other_objects: true
  seed: 0
  num_threads: 1
environment:
  skill: pull
  task: ""
  tasks_dir: ""
  simulator_preset: head
  shuffle_other_objects: true
  heuristic_probability: 0.90000000000000002
  heuristic_noise: 0.050000000000000003
  scene_retries: 5
  scene:
    max_attempts: 500
    attempts_per_variant: 100
    pose_attempts: 10
    drop_height: 0.050000000000000003
    tipping_probability: 0.10000000000000001
    random_robot_start: true
    robot_start_attempts: 10
    settle: true
    settle_check_time: 0.10000000000000001
    settle_tolerance: 0.002
    box_sizes: head
    predicates:
      workspace_x_min: 0.40000000000000002
      workspace_radius: 0.69999999999999996
      operational_x_min: 0.5
      operational_x_max: 0.59999999999999998
      obstruction_x_min: 0.57499999999999996
      table_x_min: 0.28000000000000003
      aabb_epsilon: 0.050000000000000003
      on_distance: 0.040000000000000001
      upright_cos: 0.98999999999999999
      aligned_max_angle: 0.10000000000000001
      aligned_slack: 0.050000000000000003
      poslimit_eps: 0.01
      poslimit_slack: 0.01
      grasp_slack: 0.0050000000000000001
test:
  episodes: 1000
  planner_noise: 0.29999999999999999
  calibration_bins: 10
