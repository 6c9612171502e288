# motion_study world: a plain corridor 2 m wide and 24 m long, nothing on its walls (issue 11's
# legs angled 25 deg toward a wall). Default lighting.
name: plain_2m
floor:   {albedo: 0.35}
ceiling: {height: 2.6, albedo: 0.85}
walls:
  - {from: [-1.0, -1.0], to: [-1.0, 23.0], albedo: 0.75}
  - {from: [ 1.0, -1.0], to: [ 1.0, 23.0], albedo: 0.75}
  - {from: [-1.0, -1.0], to: [ 1.0, -1.0], albedo: 0.70}
  - {from: [-1.0, 23.0], to: [ 1.0, 23.0], albedo: 0.70}
start: {position: [0.0, 0.0], heading_deg: 90.0}
goals:
  - {position: [0.0, 21.5], radius: 0.75}
