stap::msg::GetStateRequest
header:
  client_id: ""
  sequence_number: 0
