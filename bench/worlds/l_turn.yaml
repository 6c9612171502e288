# motion_study world: a generated L corridor turning left (the first leg 2.17 m wide, the branch
# 1.81 m wide, its centreline at y = 7.23); legs in the first stretch. Made by:
#   omninav worlds generate --seed 11: world 27, L (left), legs 8.03 + 8.51 m, widths 2.17 / 1.81 m, shortest free path 11.87 m
name: l_turn
floor: {albedo: 0.39}
ceiling: {height: 2.457, albedo: 0.8}
walls:
  - {from: [1.0845, -0.796], to: [1.0845, 8.1345], height: 2.457, albedo: 0.74}
  - {from: [1.0845, 8.1345], to: [-8.513, 8.1345], height: 2.457, albedo: 0.75}
  - {from: [-1.0845, -0.796], to: [-1.0845, 6.3255], height: 2.457, albedo: 0.79}
  - {from: [-1.0845, 6.3255], to: [-8.513, 6.3255], height: 2.457, albedo: 0.75}
  - {from: [-1.0845, -0.796], to: [1.0845, -0.796], height: 2.457, albedo: 0.75}
  - {from: [-8.513, 6.3255], to: [-8.513, 8.1345], height: 2.457, albedo: 0.79}
panels:
  - {from: [1.0845, 0.265], to: [1.0845, 1.285], bottom: 0, top: 2.06, albedo: 0.3}
  - {from: [1.0845, 0.325], to: [1.0845, 1.225], bottom: 0, top: 2, albedo: 0.45}
  - {from: [1.0845, 1.045], to: [1.0845, 1.165], bottom: 0.98, top: 1.03, albedo: 0.15}
  - {from: [1.0845, 1.735], to: [1.0845, 2.755], bottom: 0, top: 2.06, albedo: 0.3}
  - {from: [1.0845, 1.795], to: [1.0845, 2.695], bottom: 0, top: 2, albedo: 0.45}
  - {from: [1.0845, 2.515], to: [1.0845, 2.635], bottom: 0.98, top: 1.03, albedo: 0.15}
  - {from: [1.0845, 3.396], to: [1.0845, 4.416], bottom: 0, top: 2.06, albedo: 0.3}
  - {from: [1.0845, 3.456], to: [1.0845, 4.356], bottom: 0, top: 2, albedo: 0.45}
  - {from: [1.0845, 4.176], to: [1.0845, 4.296], bottom: 0.98, top: 1.03, albedo: 0.15}
  - {from: [1.0845, 6.575], to: [1.0845, 7.57], bottom: 1.031, top: 1.781, albedo: 0.42}
  - {from: [-0.2005, 8.1345], to: [-8.2715, 8.1345], bottom: 0, top: 0.08, albedo: 0.25}
  - {from: [-0.0995, 8.1345], to: [-1.1195, 8.1345], bottom: 0, top: 2.06, albedo: 0.3}
  - {from: [-0.1595, 8.1345], to: [-1.0595, 8.1345], bottom: 0, top: 2, albedo: 0.45}
  - {from: [-0.8795, 8.1345], to: [-0.9995, 8.1345], bottom: 0.98, top: 1.03, albedo: 0.15}
  - {from: [-1.5955, 8.1345], to: [-2.1915, 8.1345], bottom: 1.101, top: 1.98, albedo: 0.32}
  - {from: [-5.1635, 8.1345], to: [-6.1835, 8.1345], bottom: 0, top: 2.06, albedo: 0.3}
  - {from: [-5.2235, 8.1345], to: [-6.1235, 8.1345], bottom: 0, top: 2, albedo: 0.45}
  - {from: [-5.9435, 8.1345], to: [-6.0635, 8.1345], bottom: 0.98, top: 1.03, albedo: 0.15}
  - {from: [-6.8275, 8.1345], to: [-7.8475, 8.1345], bottom: 0, top: 2.06, albedo: 0.3}
  - {from: [-6.8875, 8.1345], to: [-7.7875, 8.1345], bottom: 0, top: 2, albedo: 0.45}
  - {from: [-7.6075, 8.1345], to: [-7.7275, 8.1345], bottom: 0.98, top: 1.03, albedo: 0.15}
  - {from: [-1.0845, 0.624], to: [-1.0845, 4.825], bottom: 0, top: 0.08, albedo: 0.25}
  - {from: [-5.5525, 6.3255], to: [-6.5725, 6.3255], bottom: 0, top: 2.06, albedo: 0.3}
  - {from: [-5.6125, 6.3255], to: [-6.5125, 6.3255], bottom: 0, top: 2, albedo: 0.45}
  - {from: [-6.3325, 6.3255], to: [-6.4525, 6.3255], bottom: 0.98, top: 1.03, albedo: 0.15}
  - {from: [-0.6945, -0.796], to: [0.3255, -0.796], bottom: 0, top: 2.06, albedo: 0.3}
  - {from: [-0.6345, -0.796], to: [0.2655, -0.796], bottom: 0, top: 2, albedo: 0.45}
  - {from: [0.0855, -0.796], to: [0.2055, -0.796], bottom: 0.98, top: 1.03, albedo: 0.15}
  - {from: [-8.513, 6.5445], to: [-8.513, 7.5645], bottom: 0, top: 2.06, albedo: 0.3}
  - {from: [-8.513, 6.6045], to: [-8.513, 7.5045], bottom: 0, top: 2, albedo: 0.45}
  - {from: [-8.513, 7.3245], to: [-8.513, 7.4445], bottom: 0.98, top: 1.03, albedo: 0.15}
start: {position: [0, 0], heading_deg: 90}
goals:
  - {position: [-7.101, 7.23], radius: 1}
robot: {radius: 0.25}
max_stops: 29
