%YAML:1.0
---
calibration_time: "Thu Jan  1 00:00:00 2025"
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 160., 0., 320.4, 0., 160.5, 240.6, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 4
   dt: d
   data: [ -0.01, 0.002, 0., 0. ]
xi: 0.85
