stap::msg::SetParametersRequest
header:
  client_id: ""
  sequence_number: 0
parameters:
  - name: safety_margin
    value_yaml: 0.02
    type: ""
    description: ""
    constraint: ""
  - name: planner.time_limit
    value_yaml: 0.5
    type: ""
    description: ""
    constraint: ""
  - name: planner.planner
    value_yaml: PRM
    type: ""
    description: ""
    constraint: ""
