# From `omninav worlds generate --count 50 --seed 9301 --clutter 2 --people 1` (world 10, gen_0010_S): a person crosses the far end of the corridor, 8.8 m ahead of the leg in tests/planes (issue 13).
name: person_far_end
floor: {albedo: 0.35}
ceiling: {height: 2.606, albedo: 0.84}
walls:
  - {from: [-1.445, -0.759], to: [-1.445, 14.196], height: 2.606, albedo: 0.83}
  - {from: [1.445, -0.759], to: [1.445, 14.196], height: 2.606, albedo: 0.79}
  - {from: [-1.445, -0.759], to: [1.445, -0.759], height: 2.606, albedo: 0.78}
  - {from: [-1.445, 14.196], to: [1.445, 14.196], height: 2.606, albedo: 0.8}
boxes:
  - {center: [-0.936, 10.8205], size: [0.476, 0.496], height: 0.557, yaw_deg: 0, albedo: 0.54}
  - {center: [1.084, 10.635], size: [0.664, 0.568], height: 0.518, yaw_deg: 0, albedo: 0.51}
cylinders:
  - {center: [0.9792, 7.3532], radius: 0.139, height: 2.606, albedo: 0.51}
  - {center: [1.0137, 5.6394], radius: 0.227, height: 2.606, albedo: 0.49}
tables:
  - {center: [-0.9787, 6.2488], size: [0.47, 0.47], height: 0.45, yaw_deg: 7.186, top_thickness: 0.03, leg_radius: 0.015, albedo: 0.41}
people:
  - {path: [[1.138, 12.5141], [-0.238, 12.5141]], speed: 0.602, radius: 0.207, height: 1.741, albedo: 0.42, start_offset_m: 0.073}
panels:
  - {from: [-1.445, 5.865], to: [-1.445, 11.19], bottom: 0, top: 0.08, albedo: 0.25}
  - {from: [-1.445, 0.673], to: [-1.445, 1.611], bottom: 1.18, top: 1.952, albedo: 0.4}
  - {from: [1.445, 3.343], to: [1.445, 4.363], bottom: 0, top: 2.06, albedo: 0.3}
  - {from: [1.445, 3.403], to: [1.445, 4.303], bottom: 0, top: 2, albedo: 0.45}
  - {from: [1.445, 4.123], to: [1.445, 4.243], bottom: 0.98, top: 1.03, albedo: 0.15}
  - {from: [1.445, 8.283], to: [1.445, 9.303], bottom: 0, top: 2.06, albedo: 0.3}
  - {from: [1.445, 8.343], to: [1.445, 9.243], bottom: 0, top: 2, albedo: 0.45}
  - {from: [1.445, 9.063], to: [1.445, 9.183], bottom: 0.98, top: 1.03, albedo: 0.15}
  - {from: [1.445, 9.959], to: [1.445, 10.979], bottom: 0, top: 2.06, albedo: 0.3}
  - {from: [1.445, 10.019], to: [1.445, 10.919], bottom: 0, top: 2, albedo: 0.45}
  - {from: [1.445, 10.739], to: [1.445, 10.859], bottom: 0.98, top: 1.03, albedo: 0.15}
  - {from: [1.445, 11.764], to: [1.445, 12.784], bottom: 0, top: 2.06, albedo: 0.3}
  - {from: [1.445, 11.824], to: [1.445, 12.724], bottom: 0, top: 2, albedo: 0.45}
  - {from: [1.445, 12.544], to: [1.445, 12.664], bottom: 0.98, top: 1.03, albedo: 0.15}
  - {from: [-1.213, -0.759], to: [-0.193, -0.759], bottom: 0, top: 2.06, albedo: 0.3}
  - {from: [-1.153, -0.759], to: [-0.253, -0.759], bottom: 0, top: 2, albedo: 0.45}
  - {from: [-0.433, -0.759], to: [-0.313, -0.759], bottom: 0.98, top: 1.03, albedo: 0.15}
  - {from: [0.143, -0.759], to: [1.163, -0.759], bottom: 0, top: 2.06, albedo: 0.3}
  - {from: [0.203, -0.759], to: [1.103, -0.759], bottom: 0, top: 2, albedo: 0.45}
  - {from: [0.923, -0.759], to: [1.043, -0.759], bottom: 0.98, top: 1.03, albedo: 0.15}
  - {from: [-1.103, 14.196], to: [-0.083, 14.196], bottom: 0, top: 2.06, albedo: 0.3}
  - {from: [-1.043, 14.196], to: [-0.143, 14.196], bottom: 0, top: 2, albedo: 0.45}
  - {from: [-0.323, 14.196], to: [-0.203, 14.196], bottom: 0.98, top: 1.03, albedo: 0.15}
  - {from: [0.218, 14.196], to: [1.238, 14.196], bottom: 0, top: 2.06, albedo: 0.3}
  - {from: [0.278, 14.196], to: [1.178, 14.196], bottom: 0, top: 2, albedo: 0.45}
  - {from: [0.998, 14.196], to: [1.118, 14.196], bottom: 0.98, top: 1.03, albedo: 0.15}
start: {position: [0, 0], heading_deg: 90}
goals:
  - {position: [0, 12.599], radius: 1}
robot: {radius: 0.25}
max_stops: 29
