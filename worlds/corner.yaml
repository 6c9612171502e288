# An L-shaped corridor 1.8 m wide, as in the second experiment of seed 000 (Fig. 14): the robot
# starts 4.5 m before a right-hand turn; the goal is 4 m into the other branch.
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
  - {from: [-0.90,  1.94], to: [-0.90,  2.96], bottom: 0.0, top: 2.06, albedo: 0.30}  # door frame
  - {from: [-0.9, 2.0], to: [-0.9, 2.9], bottom: 0.0, top: 2.0, albedo: 0.45}  # door
  - {from: [-0.90,  2.72], to: [-0.90,  2.84], bottom: 0.98, top: 1.03, albedo: 0.15}  # handle
  - {from: [ 2.94,  6.90], to: [ 3.96,  6.90], bottom: 0.0, top: 2.06, albedo: 0.30}  # door frame
  - {from: [ 3.0, 6.9], to: [ 3.9, 6.9], bottom: 0.0, top: 2.0, albedo: 0.45}  # door
  - {from: [ 3.72,  6.90], to: [ 3.84,  6.90], bottom: 0.98, top: 1.03, albedo: 0.15}  # handle
start: {position: [0.0, 1.5], heading_deg: 90.0}
goals:
  - {position: [4.5, 6.0], radius: 0.75}
robot: {radius: 0.25}
max_stops: 20
