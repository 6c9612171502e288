# motion_study world: a generated T junction (the first leg 2.18 m wide, the crossing 2.37 m wide,
# its centreline at y = 12.326); legs start 3 m before it. Made by:
#   omninav worlds generate --seed 11: world 22, T, legs 12.88 + 5.84 + 11.15 m, widths 2.18 / 2.37 m, shortest free path 14.05 m
name: t_junction
floor: {albedo: 0.34}
ceiling: {height: 2.574, albedo: 0.9}
walls:
  - {from: [-1.0885, -0.557], to: [-1.0885, 11.1415], height: 2.574, albedo: 0.8}
  - {from: [1.0885, -0.557], to: [1.0885, 11.1415], height: 2.574, albedo: 0.76}
  - {from: [-1.0885, -0.557], to: [1.0885, -0.557], height: 2.574, albedo: 0.78}
  - {from: [-5.845, 13.5105], to: [11.148, 13.5105], height: 2.574, albedo: 0.75}
  - {from: [-5.845, 11.1415], to: [-1.0885, 11.1415], height: 2.574, albedo: 0.8}
  - {from: [1.0885, 11.1415], to: [11.148, 11.1415], height: 2.574, albedo: 0.75}
  - {from: [-5.845, 11.1415], to: [-5.845, 13.5105], height: 2.574, albedo: 0.75}
  - {from: [11.148, 11.1415], to: [11.148, 13.5105], height: 2.574, albedo: 0.78}
panels:
  - {from: [-1.0885, 0.266], to: [-1.0885, 9.654], bottom: 0, top: 0.08, albedo: 0.25}
  - {from: [-1.0885, 2.43], to: [-1.0885, 3.45], bottom: 0, top: 2.06, albedo: 0.3}
  - {from: [-1.0885, 2.49], to: [-1.0885, 3.39], bottom: 0, top: 2, albedo: 0.45}
  - {from: [-1.0885, 3.21], to: [-1.0885, 3.33], bottom: 0.98, top: 1.03, albedo: 0.15}
  - {from: [1.0885, 0.499], to: [1.0885, 8.844], bottom: 0, top: 0.08, albedo: 0.25}
  - {from: [1.0885, -0.119], to: [1.0885, 0.901], bottom: 0, top: 2.06, albedo: 0.3}
  - {from: [1.0885, -0.059], to: [1.0885, 0.841], bottom: 0, top: 2, albedo: 0.45}
  - {from: [1.0885, 0.661], to: [1.0885, 0.781], bottom: 0.98, top: 1.03, albedo: 0.15}
  - {from: [1.0885, 7.563], to: [1.0885, 8.583], bottom: 0, top: 2.06, albedo: 0.3}
  - {from: [1.0885, 7.623], to: [1.0885, 8.523], bottom: 0, top: 2, albedo: 0.45}
  - {from: [1.0885, 8.343], to: [1.0885, 8.463], bottom: 0.98, top: 1.03, albedo: 0.15}
  - {from: [1.0885, 9.533], to: [1.0885, 10.553], bottom: 0, top: 2.06, albedo: 0.3}
  - {from: [1.0885, 9.593], to: [1.0885, 10.493], bottom: 0, top: 2, albedo: 0.45}
  - {from: [1.0885, 10.313], to: [1.0885, 10.433], bottom: 0.98, top: 1.03, albedo: 0.15}
  - {from: [-0.3565, -0.557], to: [0.4235, -0.557], bottom: 0.994, top: 1.581, albedo: 0.32}
  - {from: [-4.9, 11.1415], to: [-2.438, 11.1415], bottom: 0, top: 0.08, albedo: 0.25}
  - {from: [-5.597, 11.1415], to: [-4.577, 11.1415], bottom: 0, top: 2.06, albedo: 0.3}
  - {from: [-5.537, 11.1415], to: [-4.637, 11.1415], bottom: 0, top: 2, albedo: 0.45}
  - {from: [-4.817, 11.1415], to: [-4.697, 11.1415], bottom: 0.98, top: 1.03, albedo: 0.15}
  - {from: [-4.097, 11.1415], to: [-3.077, 11.1415], bottom: 0, top: 2.06, albedo: 0.3}
  - {from: [-4.037, 11.1415], to: [-3.137, 11.1415], bottom: 0, top: 2, albedo: 0.45}
  - {from: [-3.317, 11.1415], to: [-3.197, 11.1415], bottom: 0.98, top: 1.03, albedo: 0.15}
  - {from: [-2.707, 11.1415], to: [-1.687, 11.1415], bottom: 0, top: 2.06, albedo: 0.3}
  - {from: [-2.647, 11.1415], to: [-1.747, 11.1415], bottom: 0, top: 2, albedo: 0.45}
  - {from: [-1.927, 11.1415], to: [-1.807, 11.1415], bottom: 0.98, top: 1.03, albedo: 0.15}
  - {from: [3.7875, 11.1415], to: [10.8745, 11.1415], bottom: 0, top: 0.08, albedo: 0.25}
  - {from: [1.6885, 11.1415], to: [2.2285, 11.1415], bottom: 1.028, top: 1.584, albedo: 0.54}
  - {from: [-5.845, 11.1975], to: [-5.845, 12.7595], bottom: 0, top: 0.08, albedo: 0.25}
  - {from: [-5.845, 11.4615], to: [-5.845, 12.4815], bottom: 0, top: 2.06, albedo: 0.3}
  - {from: [-5.845, 11.5215], to: [-5.845, 12.4215], bottom: 0, top: 2, albedo: 0.45}
  - {from: [-5.845, 12.2415], to: [-5.845, 12.3615], bottom: 0.98, top: 1.03, albedo: 0.15}
  - {from: [11.148, 12.1535], to: [11.148, 13.1735], bottom: 0, top: 2.06, albedo: 0.3}
  - {from: [11.148, 12.2135], to: [11.148, 13.1135], bottom: 0, top: 2, albedo: 0.45}
  - {from: [11.148, 12.9335], to: [11.148, 13.0535], bottom: 0.98, top: 1.03, albedo: 0.15}
start: {position: [0, 0], heading_deg: 90}
goals:
  - {position: [-4.402, 12.326], radius: 1}
  - {position: [9.697, 12.326], radius: 1}
robot: {radius: 0.25}
max_stops: 33
