stap::msg::GetParametersRequest
header:
  client_id: ""
  sequence_number: 0
names:
  - safety_margin
  - planner.time_limit
