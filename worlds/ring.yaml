# A ring corridor 2 m wide round two rooms of 6 m x 6 m whose doors face away from each other
# (issue 30's floor for maps and exploration): the robot starts in the west room facing its
# door, the goal is in the east room, 6 m away through the wall between them and some 27 m by
# the ring. The straight bearing to the goal leads into the wall; a robot that keeps no map
# turns about in its room. Closed doors (frame, leaf, handle) and a few posters on the ring's
# outer wall; the rooms' walls are plain.
name: ring
floor:   {albedo: 0.35}
ceiling: {height: 2.6, albedo: 0.85}
walls:
  # the ring's outer wall
  - {from: [-8.0, -5.0], to: [ 8.0, -5.0], albedo: 0.75}
  - {from: [ 8.0, -5.0], to: [ 8.0,  5.0], albedo: 0.72}
  - {from: [ 8.0,  5.0], to: [-8.0,  5.0], albedo: 0.75}
  - {from: [-8.0,  5.0], to: [-8.0, -5.0], albedo: 0.72}
  # the rooms' block: north and south walls, the wall between the rooms
  - {from: [-6.0,  3.0], to: [ 6.0,  3.0], albedo: 0.78}
  - {from: [-6.0, -3.0], to: [ 6.0, -3.0], albedo: 0.78}
  - {from: [ 0.0, -3.0], to: [ 0.0,  3.0], albedo: 0.70}
  # the west room's west wall, its door opening 1 m wide at y = 0
  - {from: [-6.0, -3.0], to: [-6.0, -0.5], albedo: 0.74}
  - {from: [-6.0,  0.5], to: [-6.0,  3.0], albedo: 0.74}
  # the east room's east wall, its door opening facing the other way
  - {from: [ 6.0, -3.0], to: [ 6.0, -0.5], albedo: 0.74}
  - {from: [ 6.0,  0.5], to: [ 6.0,  3.0], albedo: 0.74}
panels:
  # door frames round the two openings (the leaves stand open)
  - {from: [-6.0, -0.56], to: [-6.0, -0.5], bottom: 0.0, top: 2.06, albedo: 0.30}
  - {from: [-6.0,  0.5], to: [-6.0,  0.56], bottom: 0.0, top: 2.06, albedo: 0.30}
  - {from: [ 6.0, -0.56], to: [ 6.0, -0.5], bottom: 0.0, top: 2.06, albedo: 0.30}
  - {from: [ 6.0,  0.5], to: [ 6.0,  0.56], bottom: 0.0, top: 2.06, albedo: 0.30}
  # closed doors on the ring's outer wall: frame, leaf, handle
  - {from: [-3.56,  5.0], to: [-2.44,  5.0], bottom: 0.0, top: 2.06, albedo: 0.30}
  - {from: [-3.5,   5.0], to: [-2.5,   5.0], bottom: 0.0, top: 2.00, albedo: 0.45}
  - {from: [-2.72,  5.0], to: [-2.60,  5.0], bottom: 0.98, top: 1.03, albedo: 0.15}
  - {from: [ 2.44, -5.0], to: [ 3.56, -5.0], bottom: 0.0, top: 2.06, albedo: 0.30}
  - {from: [ 2.5,  -5.0], to: [ 3.5,  -5.0], bottom: 0.0, top: 2.00, albedo: 0.45}
  - {from: [ 2.60, -5.0], to: [ 2.72, -5.0], bottom: 0.98, top: 1.03, albedo: 0.15}
  - {from: [ 8.0,   2.44], to: [ 8.0,  3.56], bottom: 0.0, top: 2.06, albedo: 0.30}
  - {from: [ 8.0,   2.5], to: [ 8.0,   3.5], bottom: 0.0, top: 2.00, albedo: 0.45}
  - {from: [ 8.0,   3.28], to: [ 8.0,  3.40], bottom: 0.98, top: 1.03, albedo: 0.15}
  # posters on the outer wall and the rooms' block
  - {from: [ 1.0,   5.0], to: [ 1.8,   5.0], bottom: 1.1, top: 1.7, albedo: 0.20}
  - {from: [-1.8,  -5.0], to: [-1.0,  -5.0], bottom: 1.1, top: 1.7, albedo: 0.55}
  - {from: [-8.0,  -2.6], to: [-8.0,  -1.8], bottom: 1.1, top: 1.7, albedo: 0.25}
  - {from: [ 4.2,   3.0], to: [ 3.4,   3.0], bottom: 1.1, top: 1.7, albedo: 0.50}
  - {from: [-3.4,  -3.0], to: [-4.2,  -3.0], bottom: 1.1, top: 1.7, albedo: 0.22}
  # baseboards along the ring
  - {from: [-8.0,  5.0], to: [-3.6,  5.0], bottom: 0.0, top: 0.08, albedo: 0.25}
  - {from: [ 8.0, -5.0], to: [ 3.6, -5.0], bottom: 0.0, top: 0.08, albedo: 0.25}
start: {position: [-3.0, 0.0], heading_deg: 180.0}
goals:
  - {position: [3.0, 0.0], radius: 0.75}
robot: {radius: 0.25}
max_stops: 100
