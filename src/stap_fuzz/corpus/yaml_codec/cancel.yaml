stap::msg::CancelRequest
header:
  client_id: ""
  sequence_number: 0
