# motion_study camera: a narrow field of view, 800x800, focal 550 px and an annulus starting at
# 100 px: -55 to +6 deg of elevation (61 deg; default: 85). Little of the floor beside the robot
# and almost nothing above the horizon; 306 px/rad.
model: hyperboloid
image: {width: 800, height: 800}
mirror: {a: 0.030, b: 0.020}
focal_px: 550.0
principal_point: [399.5, 399.5]
valid_radius_px: [100.0, 390.0]
distortion: [0.0, 0.0]
mount: {height_m: 1.0, yaw_deg: 0.0}
