# motion_study camera: the default mirror and 800x800 image with a shorter focal length (300 px),
# so the same annulus sees less floor and more ceiling: -61 to +30 deg of elevation (default:
# -70 to +15); 340 px/rad. The camera of issue 11's reported failures.
model: hyperboloid
image: {width: 800, height: 800}
mirror: {a: 0.030, b: 0.020}
focal_px: 300.0
principal_point: [399.5, 399.5]
valid_radius_px: [45.0, 390.0]
distortion: [0.0, 0.0]
mount: {height_m: 1.0, yaw_deg: 0.0}
