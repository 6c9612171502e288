# An L-shaped corridor 1.8 m wide, as in the second experiment of seed 000 (Fig. 14): the robot
# starts 4.5 m before a right-hand turn; the goal is 4.5 m into the other branch. Doors (frame,
# leaf, handle) on both legs and a stretch of baseboard, otherwise plain walls.
name: corner
floor:   {albedo: 0.35}
ceiling: {height: 2.6, albedo: 0.85}
walls:
  - {from: [-0.9, -1.0], to: [-0.9, 6.9], albedo: 0.75}   # outer (left) wall of the first leg
  - {from: [-0.9, 6.9],  to: [ 8.0, 6.9], albedo: 0.75}   # end wall, outer wall of the second leg
  - {from: [ 0.9, -1.0], to: [ 0.9, 5.1], albedo: 0.75}   # inner wall of the first leg
  - {from: [ 0.9, 5.1],  to: [ 8.0, 5.1], albedo: 0.75}   # inner wall of the second leg
  - {from: [-0.9, -1.0], to: [ 0.9, -1.0], albedo: 0.70}
  - {from: [ 8.0, 5.1],  to: [ 8.0, 6.9], albedo: 0.70}
panels:
  # doors: frame, leaf and handle (later panels paint over earlier ones)
  - {from: [-0.90,  1.94], to: [-0.90,  2.96], bottom: 0.0, top: 2.06, albedo: 0.30}
  - {from: [-0.90,  2.00], to: [-0.90,  2.90], bottom: 0.0, top: 2.00, albedo: 0.45}
  - {from: [-0.90,  2.72], to: [-0.90,  2.84], bottom: 0.98, top: 1.03, albedo: 0.15}
  - {from: [ 0.90,  0.44], to: [ 0.90,  1.46], bottom: 0.0, top: 2.06, albedo: 0.30}
  - {from: [ 0.90,  0.50], to: [ 0.90,  1.40], bottom: 0.0, top: 2.00, albedo: 0.45}
  - {from: [ 0.90,  1.22], to: [ 0.90,  1.34], bottom: 0.98, top: 1.03, albedo: 0.15}
  - {from: [ 0.90,  3.54], to: [ 0.90,  4.56], bottom: 0.0, top: 2.06, albedo: 0.30}
  - {from: [ 0.90,  3.60], to: [ 0.90,  4.50], bottom: 0.0, top: 2.00, albedo: 0.45}
  - {from: [ 0.90,  4.32], to: [ 0.90,  4.44], bottom: 0.98, top: 1.03, albedo: 0.15}
  - {from: [-0.44,  6.90], to: [ 0.58,  6.90], bottom: 0.0, top: 2.06, albedo: 0.30}
  - {from: [-0.38,  6.90], to: [ 0.52,  6.90], bottom: 0.0, top: 2.00, albedo: 0.45}
  - {from: [ 0.34,  6.90], to: [ 0.46,  6.90], bottom: 0.98, top: 1.03, albedo: 0.15}
  - {from: [ 2.94,  6.90], to: [ 3.96,  6.90], bottom: 0.0, top: 2.06, albedo: 0.30}
  - {from: [ 3.00,  6.90], to: [ 3.90,  6.90], bottom: 0.0, top: 2.00, albedo: 0.45}
  - {from: [ 3.72,  6.90], to: [ 3.84,  6.90], bottom: 0.98, top: 1.03, albedo: 0.15}
  - {from: [ 5.04,  5.10], to: [ 6.06,  5.10], bottom: 0.0, top: 2.06, albedo: 0.30}
  - {from: [ 5.10,  5.10], to: [ 6.00,  5.10], bottom: 0.0, top: 2.00, albedo: 0.45}
  - {from: [ 5.82,  5.10], to: [ 5.94,  5.10], bottom: 0.98, top: 1.03, albedo: 0.15}
  # baseboard
  - {from: [-0.9, 3.5], to: [-0.9, 6.9], bottom: 0.0, top: 0.08, albedo: 0.25}
start: {position: [0.0, 1.5], heading_deg: 90.0}
goals:
  - {position: [4.5, 6.0], radius: 0.75}
robot: {radius: 0.25}
max_stops: 20
