# motion_study world: plain_2m with one door on each wall (issue 11's second case: "a leg angled
# 25 deg toward a wall in a plain 2 m corridor ... though the image shows a door and both end
# walls"). Doors as the generator draws them: frame, leaf, handle.
name: plain_2m_door
floor:   {albedo: 0.35}
ceiling: {height: 2.6, albedo: 0.85}
walls:
  - {from: [-1.0, -1.0], to: [-1.0, 23.0], albedo: 0.75}
  - {from: [ 1.0, -1.0], to: [ 1.0, 23.0], albedo: 0.75}
  - {from: [-1.0, -1.0], to: [ 1.0, -1.0], albedo: 0.70}
  - {from: [-1.0, 23.0], to: [ 1.0, 23.0], albedo: 0.70}
panels:
  - {from: [-1.0, 11.0], to: [-1.0, 12.02], bottom: 0, top: 2.06, albedo: 0.3}
  - {from: [-1.0, 11.06], to: [-1.0, 11.96], bottom: 0, top: 2, albedo: 0.45}
  - {from: [-1.0, 11.78], to: [-1.0, 11.9], bottom: 0.98, top: 1.03, albedo: 0.15}
  - {from: [1.0, 8.5], to: [1.0, 9.52], bottom: 0, top: 2.06, albedo: 0.3}
  - {from: [1.0, 8.56], to: [1.0, 9.46], bottom: 0, top: 2, albedo: 0.45}
  - {from: [1.0, 8.62], to: [1.0, 8.74], bottom: 0.98, top: 1.03, albedo: 0.15}
start: {position: [0.0, 0.0], heading_deg: 90.0}
goals:
  - {position: [0.0, 21.5], radius: 0.75}
