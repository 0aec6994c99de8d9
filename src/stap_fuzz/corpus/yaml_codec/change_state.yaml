stap::msg::ChangeLifecycleStateRequest
header:
  client_id: ""
  sequence_number: 0
transition: TRANSITION_ACTIVATE
