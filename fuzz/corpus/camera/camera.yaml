%YAML:1.0
---
# crashlab camera: pinhole + OpenCV distortion; pose camera_from_world (floor z = 0, x east, y north, z up; metres)
image_width: 320
image_height: 240
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 2.2850368107873834e+02, 0., 1.5950000000000000e+02, 0.,
       2.2850368107873834e+02, 1.1950000000000000e+02, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
camera_from_world_rotation: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1., 0., 0., 0., -1., 0., 0., 0., -1. ]
camera_from_world_translation_m: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ 1.9541136301070250e-01, -3.7880520100082565e-01,
       1.2965827125452007e+00 ]
