# corridor_20m with a table ahead of the robot, off the centre line (issue 13): its top's front edge
# lies across the way, too uncertain for the planes; the legs alone leave the way open between them.
name: table_ahead
floor:   {albedo: 0.35}
ceiling: {height: 2.6, albedo: 0.85}
walls:
  - {from: [-0.9, -1.0], to: [-0.9, 21.0], albedo: 0.75}
  - {from: [ 0.9, -1.0], to: [ 0.9, 21.0], albedo: 0.75}
  - {from: [-0.9, -1.0], to: [ 0.9, -1.0], albedo: 0.70}
  - {from: [-0.9, 21.0], to: [ 0.9, 21.0], albedo: 0.70}
panels:
  # doors: frame, leaf and handle (later panels paint over earlier ones)
  - {from: [-0.90,  2.94], to: [-0.90,  3.96], bottom: 0.0, top: 2.06, albedo: 0.30}  # door frame
  - {from: [-0.9, 3.0],  to: [-0.9, 3.9],  bottom: 0.0, top: 2.0, albedo: 0.45}  # door
  - {from: [-0.90,  3.72], to: [-0.90,  3.84], bottom: 0.98, top: 1.03, albedo: 0.15}  # handle
  - {from: [ 0.90,  7.44], to: [ 0.90,  8.46], bottom: 0.0, top: 2.06, albedo: 0.30}  # door frame
  - {from: [ 0.9, 7.5],  to: [ 0.9, 8.4],  bottom: 0.0, top: 2.0, albedo: 0.45}  # door
  - {from: [ 0.90,  8.22], to: [ 0.90,  8.34], bottom: 0.98, top: 1.03, albedo: 0.15}  # handle
  - {from: [-0.90, 11.94], to: [-0.90, 12.96], bottom: 0.0, top: 2.06, albedo: 0.30}  # door frame
  - {from: [-0.9, 12.0], to: [-0.9, 12.9], bottom: 0.0, top: 2.0, albedo: 0.45}  # door
  - {from: [-0.90, 12.72], to: [-0.90, 12.84], bottom: 0.98, top: 1.03, albedo: 0.15}  # handle
  - {from: [ 0.90, 15.94], to: [ 0.90, 16.96], bottom: 0.0, top: 2.06, albedo: 0.30}  # door frame
  - {from: [ 0.9, 16.0], to: [ 0.9, 16.9], bottom: 0.0, top: 2.0, albedo: 0.45}  # door
  - {from: [ 0.90, 16.72], to: [ 0.90, 16.84], bottom: 0.98, top: 1.03, albedo: 0.15}  # handle
  # baseboards
  - {from: [-0.9, 5.0],  to: [-0.9, 10.0], bottom: 0.0, top: 0.08, albedo: 0.25}
  - {from: [ 0.9, 10.0], to: [ 0.9, 15.0], bottom: 0.0, top: 0.08, albedo: 0.25}
start: {position: [0.0, 0.0], heading_deg: 90.0}
goals:
  - {position: [0.0, 19.5], radius: 0.75}
robot: {radius: 0.25}
max_stops: 40
tables:
  - {center: [0.25, 7.6], size: [0.8, 0.6], height: 0.74, top_thickness: 0.03, leg_radius: 0.025, albedo: 0.55}
