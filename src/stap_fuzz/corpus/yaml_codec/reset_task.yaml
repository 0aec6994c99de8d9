stap::msg::ResetRequest
header:
  client_id: seed
  sequence_number: 0
task: hook_reach_1
task_yaml: ""
seed: 3
