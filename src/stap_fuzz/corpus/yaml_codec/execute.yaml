stap::msg::ExecutePrimitiveRequest
header:
  client_id: ""
  sequence_number: 0
call:
  skill: pick
  arguments:
    - hook
    - table
  action:
    - 0.10000000000000001
    - -0.20000000000000001
    - 0.29999999999999999
    - 0
