# Perception of the cell (stap_perception PerceptionConfig). The apriltag section uses apriltag_ros's parameter
# names; mounts say where each tag frame is glued (tag centre in the object frame, face up, bitmap x axis at yaw).
apriltag:
  family: 36h11
  size: 0.08
  max_hamming: 1
  detector:
    threads: 1
    decimate: 1.0
    blur: 0.0
    refine: true
    sharpening: 0.25
    debug: false
  tag:
    ids: [0, 1, 2, 3, 10, 20, 21]
    frames: [table_tag_0, table_tag_1, table_tag_2, table_tag_3, hook_tag, rack_tag_0, rack_tag_1]
    sizes: [0.08, 0.08, 0.08, 0.08, 0.045, 0.06, 0.06]
mounts:
  # Table corners, inside the table's edge with their white plates (0.14 m).
  - {frame: table_tag_0, object: table, position: [0.81, 0.36, 0.0005], yaw: 0.0}
  - {frame: table_tag_1, object: table, position: [0.81, -0.36, 0.0005], yaw: 0.0}
  - {frame: table_tag_2, object: table, position: [0.12, 0.36, 0.0005], yaw: 0.0}
  - {frame: table_tag_3, object: table, position: [0.12, -0.36, 0.0005], yaw: 0.0}
  # On a plate over the hook's handle (frame: bounding-box centre; handle along x at y = -0.09, radius 0.02).
  - {frame: hook_tag, object: hook, position: [-0.07, -0.09, 0.021], yaw: 0.0}
  # On the rack's top (frame: top-face centre), one at each end so that a box in the middle hides neither.
  - {frame: rack_tag_0, object: rack, position: [0.0, 0.105, 0.0005], yaw: 0.0}
  - {frame: rack_tag_1, object: rack, position: [0.0, -0.105, 0.0005], yaw: 0.0}
objects:
  - {name: hook, kind: hook, resting_z: 0.02, head_length: 0.2, handle_length: 0.38, handle_y: -1.0}
  - {name: rack, kind: rack, resting_z: 0.16, box_size: [0.22, 0.32, 0.16]}
# OpenCV HSV (H 0..179). Regenerate with `stap_perception calibrate`.
boxes:
  - {name: red_box, hsv_min: [172, 120, 60], hsv_max: [6, 255, 255], size: [0.05, 0.05, 0.118]}
  - {name: yellow_box, hsv_min: [20, 120, 60], hsv_max: [32, 255, 255], size: [0.057, 0.057, 0.066]}
  - {name: cyan_box, hsv_min: [86, 120, 60], hsv_max: [100, 255, 255], size: [0.058, 0.058, 0.07]}
  - {name: blue_box, hsv_min: [106, 120, 60], hsv_max: [118, 255, 255], size: [0.05, 0.05, 0.106]}
fit:
  min_pixels: 40
  open_kernel: 3
  residual_scale: 1.0
  tipped_margin: 0.55
  max_residual: 3.0
  support_margin: 0.0
  min_confidence: 0.3
table_center: [0.3, 0.0, -0.025]
table_size: [1.2, 0.9, 0.05]
# The simulated cell: stap_sim's contacts allow 1 mm of interpenetration (surface_layer), and resting objects
# sit that deep in the table or the rack. A real cell's rigid contacts: 0.
support_depth: 0.001
