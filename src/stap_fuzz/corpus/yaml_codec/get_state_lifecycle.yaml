stap::msg::GetLifecycleStateRequest
header:
  client_id: ""
  sequence_number: 0
