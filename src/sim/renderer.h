#pragma once

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>

#include "camera/calibration.h"
#include "geometry/rigid3.h"
#include "sim/world.h"

namespace omninav::sim {

struct RenderOptions {
  int samples_per_pixel = 4;   // anti-aliasing: 1, 4 (rotated grid) or 16 (4x4 jittered grid)
  double noise_sigma = 1.0;    // Gaussian sensor noise, grey levels; 0 turns it off
  double blur_sigma_px = 0.0;  // Gaussian optical blur before the noise; 0 turns it off
  double ambient = 0.35;       // irradiance reaching every surface by inter-reflection
  double exposure = 1.4;       // grey level = 255 * exposure * albedo * irradiance, clipped

  // What real cameras do (docs/design/renderer.md, "Imaging conditions"; named presets:
  // render_conditions.h). Every one is off at its default, and then the image is exactly what it
  // was without it.
  //
  // Automatic exposure changing between frames: render(pose, seed) multiplies the exposure by a
  // factor drawn uniformly in [1 - j, 1 + j] from the seed. render_radiance is never jittered.
  double exposure_jitter = 0.0;
  // Radial fall-off of brightness: radiance *= 1 - v * (r / r_max)^2, r the distance from the
  // camera's centre (Camera::center_px), r_max the annulus' outer radius (the image's half
  // diagonal when the camera has no annulus). Applied before clipping, as in a lens.
  double vignetting = 0.0;
  // Distance the camera travels along the robot's forward axis (+x) during the exposure, metres:
  // the radiance is the mean over sub-poses at the centres of N equal parts of [-L/2, +L/2]
  // around the pose. N = 1 + ceil(2 * L * median_pixels_per_radian / 1 m), clamped to [2, 16]
  // (steps of at most 0.5 px for a surface 1 m away: the floor below the camera, corridor walls)
  // and rounded up to a multiple or divisor of samples_per_pixel; each of a pixel's
  // max(N, samples_per_pixel) rays takes one sample position and one sub-pose in turn, so a
  // blurred frame costs about N / samples_per_pixel clean ones (8 / 4 at the preset).
  double motion_blur_m = 0.0;
  // 0: off; 1-100: the final 8-bit image is JPEG-encoded and decoded at this quality.
  int jpeg_quality = 0;
  // Slight surface texture: every surface's albedo is multiplied by 1 + c * n(p), n in [-1, 1] a
  // smooth value noise of the world point p in its surface's plane (three octaves, wavelengths
  // 20, 7 and 2.5 cm; an octave fades out where a pixel's footprint on the surface exceeds a
  // quarter of it, so far and grazing surfaces do not shimmer).
  double texture_contrast = 0.0;
  // Glossy floor: samples hitting the floor add gloss times the radiance seen along the ray
  // mirrored about the floor (walls, boxes, ceiling and the lamps' bright ceiling spots, shaded
  // as usual, with the same texture).
  double floor_gloss = 0.0;

  // Throws InputError naming the option when a value is impossible.
  void check() const;
};

// An upper bound of the occluder tests baking a world's light maps costs (texels times the lamps
// within reach times the occluders, four shadow rays a lamp): what bounds a world's render time
// (kMaxBakeTests in world.h; at about 1e9 tests a second on two cores).
double estimated_bake_tests(const World& world);

// Ray-casts the omnidirectional image the calibrated camera sees from a robot pose.
//
// Every pixel of the mirror's annulus is sampled at `samples_per_pixel` sub-pixel positions; each
// sample's ray (through the camera model, precomputed once) is intersected with the world's floor,
// ceiling, walls, boxes, panels, cylinders (side and top disk), tables (a slab on four round
// legs) and people (cylinders at the frame's time). Shading is Lambertian: albedo times irradiance
// from the lamps (inverse-square, cosine, with soft shadows from their square panels) plus ambient.
// Irradiance is baked once per world into light maps (5 cm texels on walls, 10 cm on floor and
// ceiling) and looked up bilinearly, so a frame costs one intersection test per surface per sample.
// Pixels outside the annulus are black. Rendering is deterministic for a given pose and seed,
// whatever the thread count.
class Renderer {
 public:
  Renderer(const World& world, const Calibration& calib, const RenderOptions& options = {});
  ~Renderer();
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;

  // 8-bit grey image (CV_8UC1, calibration size), the world's people where they are at the
  // simulation time `time_s` (World::people; nothing else in the world moves).
  cv::Mat render(const Pose2& world_from_robot, uint64_t seed = 0, double time_s = 0.0) const;
  // The same from a full 3-D robot pose (a robot pitching or rolling on an uneven floor; its
  // x axis forward, z up). Motion blur runs along its x axis.
  cv::Mat render(const Rigid3d& world_from_robot, uint64_t seed = 0, double time_s = 0.0) const;

  // The same image before exposure jitter, blur, noise, quantisation and JPEG (CV_32FC1, grey
  // levels, clipped to 255): motion blur, vignetting, texture and gloss are in it.
  cv::Mat render_radiance(const Pose2& world_from_robot, double time_s = 0.0) const;

  // The sensor's part of render(): optical blur, noise, quantisation and JPEG, applied to a
  // radiance image. With no exposure jitter, render(pose, seed) is
  // expose(render_radiance(pose), seed): a camera standing still re-exposes one radiance.
  cv::Mat expose(cv::Mat radiance, uint64_t seed) const;

  const RenderOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace omninav::sim
