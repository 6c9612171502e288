# motion_study camera: a coarse 480x480 hyperboloid camera, focal 200 px: -64 to +26 deg of
# elevation, 194 px/rad (the default: 301).
model: hyperboloid
image: {width: 480, height: 480}
mirror: {a: 0.030, b: 0.020}
focal_px: 200.0
principal_point: [239.5, 239.5]
valid_radius_px: [27.0, 234.0]
distortion: [0.0, 0.0]
mount: {height_m: 1.0, yaw_deg: 0.0}
