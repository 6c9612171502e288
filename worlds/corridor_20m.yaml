# A straight corridor 20 m long and 1.8 m wide, as in the first experiment of seed 000 (Fig. 13):
# plain light walls on a darker floor, a few doors and two stretches of baseboard.
name: corridor_20m
floor:   {albedo: 0.35}
ceiling: {height: 2.6, albedo: 0.85}
walls:
  - {from: [-0.9, -1.0], to: [-0.9, 21.0], albedo: 0.75}
  - {from: [ 0.9, -1.0], to: [ 0.9, 21.0], albedo: 0.75}
  - {from: [-0.9, -1.0], to: [ 0.9, -1.0], albedo: 0.70}
  - {from: [-0.9, 21.0], to: [ 0.9, 21.0], albedo: 0.70}
panels:
  # doors
  - {from: [-0.9, 3.0],  to: [-0.9, 3.9],  bottom: 0.0, top: 2.0, albedo: 0.45}
  - {from: [ 0.9, 7.5],  to: [ 0.9, 8.4],  bottom: 0.0, top: 2.0, albedo: 0.45}
  - {from: [-0.9, 12.0], to: [-0.9, 12.9], bottom: 0.0, top: 2.0, albedo: 0.45}
  - {from: [ 0.9, 16.0], to: [ 0.9, 16.9], bottom: 0.0, top: 2.0, albedo: 0.45}
  # baseboards
  - {from: [-0.9, 5.0],  to: [-0.9, 10.0], bottom: 0.0, top: 0.08, albedo: 0.25}
  - {from: [ 0.9, 10.0], to: [ 0.9, 15.0], bottom: 0.0, top: 0.08, albedo: 0.25}
start: {position: [0.0, 0.0], heading_deg: 90.0}
goals:
  - {position: [0.0, 19.5], radius: 0.75}
robot: {radius: 0.25}
max_stops: 40
