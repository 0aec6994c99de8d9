stap::msg::EchoRequest
header:
  client_id: ""
  sequence_number: 0
text: ""
values:
  []
payload:
  - 1
  - 2
  - 3
delay_s: 0
