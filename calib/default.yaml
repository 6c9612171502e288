# omninav default calibration: an 800x800 hyperboloid-mirror camera, mirror focus 1.0 m above the
# floor. The annulus [45, 390] px sees from 70 deg below the horizon to 15 deg above it, so from
# the centre of a 1.8 m corridor the floor-wall boundary (48 deg below the horizon beside the
# robot, shallower further away) is in view all around.
model: hyperboloid
image: {width: 800, height: 800}
mirror: {a: 0.030, b: 0.020}
focal_px: 450.0
principal_point: [399.5, 399.5]
valid_radius_px: [45.0, 390.0]
distortion: [0.0, 0.0]
mount: {height_m: 1.0, yaw_deg: 0.0}
