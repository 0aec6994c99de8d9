# The cell camera (ROS camera-info format): 640x480, about 56 degrees across, mild barrel distortion.
# frame_id / parent_frame / parent_from_camera are the nominal mounting (optical frame in the world): above the
# far end of the table, 1.26 m from the workspace centre, looking back at the robot. Perception re-estimates the
# pose from the table tags on every image; the synthetic camera renders from this pose.
camera_name: cell_camera
frame_id: cell_camera_optical_frame
parent_frame: world
image_width: 640
image_height: 480
camera_matrix:
  rows: 3
  cols: 3
  data: [600.0, 0.0, 319.5, 0.0, 600.0, 239.5, 0.0, 0.0, 1.0]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.03, 0.01, 0.0, 0.0, 0.0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
projection_matrix:
  rows: 3
  cols: 4
  data: [600.0, 0.0, 319.5, 0.0, 0.0, 600.0, 239.5, 0.0, 0.0, 0.0, 1.0, 0.0]
parent_from_camera:
  position: [1.2, 0.0, 1.05]
  orientation: [0.676766262149984, 0.676766262149984, -0.20490833661795965, -0.20490833661795965]  # x, y, z, w
