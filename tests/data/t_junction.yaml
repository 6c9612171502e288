# Issue 13's T-junction (the robot turned back before its mouth): omninav worlds generate
# --count 24 --seed 4242, world 22, T, legs 9.89 + 8.55 + 9.07 m, widths 2.67 / 1.70 m, shortest free path 13.34 m
name: gen_0022_T
floor: {albedo: 0.39}
ceiling: {height: 2.622, albedo: 0.88}
walls:
  - {from: [-1.3335, -0.946], to: [-1.3335, 8.096], height: 2.622, albedo: 0.75}
  - {from: [1.3335, -0.946], to: [1.3335, 8.096], height: 2.622, albedo: 0.72}
  - {from: [-1.3335, -0.946], to: [1.3335, -0.946], height: 2.622, albedo: 0.72}
  - {from: [-8.551, 9.8], to: [9.068, 9.8], height: 2.622, albedo: 0.74}
  - {from: [-8.551, 8.096], to: [-1.3335, 8.096], height: 2.622, albedo: 0.72}
  - {from: [1.3335, 8.096], to: [9.068, 8.096], height: 2.622, albedo: 0.72}
  - {from: [-8.551, 8.096], to: [-8.551, 9.8], height: 2.622, albedo: 0.7}
  - {from: [9.068, 8.096], to: [9.068, 9.8], height: 2.622, albedo: 0.73}
panels:
  - {from: [-1.3335, -0.519], to: [-1.3335, 0.501], bottom: 0, top: 2.06, albedo: 0.3}
  - {from: [-1.3335, -0.459], to: [-1.3335, 0.441], bottom: 0, top: 2, albedo: 0.45}
  - {from: [-1.3335, 0.261], to: [-1.3335, 0.381], bottom: 0.98, top: 1.03, albedo: 0.15}
  - {from: [1.3335, 1.572], to: [1.3335, 8.091], bottom: 0, top: 0.08, albedo: 0.25}
  - {from: [1.3335, -0.458], to: [1.3335, 0.562], bottom: 0, top: 2.06, albedo: 0.3}
  - {from: [1.3335, -0.398], to: [1.3335, 0.502], bottom: 0, top: 2, albedo: 0.45}
  - {from: [1.3335, 0.322], to: [1.3335, 0.442], bottom: 0.98, top: 1.03, albedo: 0.15}
  - {from: [1.3335, 1.755], to: [1.3335, 2.775], bottom: 0, top: 2.06, albedo: 0.3}
  - {from: [1.3335, 1.815], to: [1.3335, 2.715], bottom: 0, top: 2, albedo: 0.45}
  - {from: [1.3335, 2.535], to: [1.3335, 2.655], bottom: 0.98, top: 1.03, albedo: 0.15}
  - {from: [0.0995, -0.946], to: [1.1195, -0.946], bottom: 0, top: 2.06, albedo: 0.3}
  - {from: [0.1595, -0.946], to: [1.0595, -0.946], bottom: 0, top: 2, albedo: 0.45}
  - {from: [0.8795, -0.946], to: [0.9995, -0.946], bottom: 0.98, top: 1.03, albedo: 0.15}
  - {from: [-1.963, 9.8], to: [-0.943, 9.8], bottom: 0, top: 2.06, albedo: 0.3}
  - {from: [-1.903, 9.8], to: [-1.003, 9.8], bottom: 0, top: 2, albedo: 0.45}
  - {from: [-1.183, 9.8], to: [-1.063, 9.8], bottom: 0.98, top: 1.03, albedo: 0.15}
  - {from: [1.638, 9.8], to: [2.658, 9.8], bottom: 0, top: 2.06, albedo: 0.3}
  - {from: [1.698, 9.8], to: [2.598, 9.8], bottom: 0, top: 2, albedo: 0.45}
  - {from: [2.418, 9.8], to: [2.538, 9.8], bottom: 0.98, top: 1.03, albedo: 0.15}
  - {from: [3.65, 9.8], to: [4.67, 9.8], bottom: 0, top: 2.06, albedo: 0.3}
  - {from: [3.71, 9.8], to: [4.61, 9.8], bottom: 0, top: 2, albedo: 0.45}
  - {from: [4.43, 9.8], to: [4.55, 9.8], bottom: 0.98, top: 1.03, albedo: 0.15}
  - {from: [-4.98, 8.096], to: [-3.96, 8.096], bottom: 0, top: 2.06, albedo: 0.3}
  - {from: [-4.92, 8.096], to: [-4.02, 8.096], bottom: 0, top: 2, albedo: 0.45}
  - {from: [-4.2, 8.096], to: [-4.08, 8.096], bottom: 0.98, top: 1.03, albedo: 0.15}
  - {from: [2.2485, 8.096], to: [8.7035, 8.096], bottom: 0, top: 0.08, albedo: 0.25}
  - {from: [-8.551, 8.538], to: [-8.551, 9.558], bottom: 0, top: 2.06, albedo: 0.3}
  - {from: [-8.551, 8.598], to: [-8.551, 9.498], bottom: 0, top: 2, albedo: 0.45}
  - {from: [-8.551, 9.318], to: [-8.551, 9.438], bottom: 0.98, top: 1.03, albedo: 0.15}
  - {from: [9.068, 8.215], to: [9.068, 9.777], bottom: 0, top: 0.08, albedo: 0.25}
  - {from: [9.068, 8.33], to: [9.068, 9.35], bottom: 0, top: 2.06, albedo: 0.3}
  - {from: [9.068, 8.39], to: [9.068, 9.29], bottom: 0, top: 2, albedo: 0.45}
  - {from: [9.068, 9.11], to: [9.068, 9.23], bottom: 0.98, top: 1.03, albedo: 0.15}
start: {position: [0, 0], heading_deg: 90}
goals:
  - {position: [-7.044, 8.948], radius: 1}
  - {position: [7.487, 8.948], radius: 1}
robot: {radius: 0.25}
max_stops: 32
