# motion_study camera: a 1280x960 hyperboloid camera (the annulus fills the image's height, 9.5 px
# from its top and bottom), focal 400 px: -61 to +26 deg of elevation, more ceiling than the
# default, finer pixels (393 px/rad).
model: hyperboloid
image: {width: 1280, height: 960}
mirror: {a: 0.030, b: 0.020}
focal_px: 400.0
principal_point: [639.5, 479.5]
valid_radius_px: [60.0, 470.0]
distortion: [0.0, 0.0]
mount: {height_m: 1.0, yaw_deg: 0.0}
