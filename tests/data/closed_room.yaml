# A closed room for the "no empty area" decision test, with a door on each wall so that the
# motion estimate has corners to track.
name: closed_room
floor:   {albedo: 0.35}
ceiling: {height: 2.6, albedo: 0.85}
walls:
  - {from: [-1.0, -1.5], to: [-1.0, 1.35]}
  - {from: [ 1.0, -1.5], to: [ 1.0, 1.35]}
  - {from: [-1.0, -1.5], to: [ 1.0, -1.5]}
  - {from: [-1.0, 1.35], to: [ 1.0, 1.35]}
panels:
  - {from: [-1.0, -0.8], to: [-1.0, 0.1], bottom: 0.0, top: 2.0, albedo: 0.45}
  - {from: [ 1.0, -0.2], to: [ 1.0, 0.7], bottom: 0.0, top: 2.0, albedo: 0.45}
  - {from: [-0.5, 1.35], to: [ 0.4, 1.35], bottom: 0.0, top: 2.0, albedo: 0.45}
  - {from: [-0.2, -1.5], to: [ 0.7, -1.5], bottom: 0.0, top: 2.0, albedo: 0.45}
lights:
  - {position: [0.0, 0.0, 2.5], intensity: 0.6}
start: {position: [0.0, -1.1], heading_deg: 90.0}
