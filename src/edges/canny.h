#pragma once

#include <opencv2/core.hpp>

namespace omninav {

// The sensor noise of an 8-bit grey image (grey levels, 1 sigma), measured in `region` (CV_8UC1,
// same size; the whole image when empty) after Immerkaer (1996): the image filtered with the
// difference of two Laplacians [[1,-2,1],[-2,4,-2],[1,-2,1]] cancels smooth shading, leaving
// 6 sigma of Gaussian noise; the median of its magnitude (0.6745 of that sigma for half-normal
// values) ignores the edges and texture that would inflate a mean.
double image_noise_sigma(const cv::Mat& gray, const cv::Mat& region = {});

// The Canny edge map (Canny 1986, the papers' [16]) that every edge stage uses — the 3-D edge
// points, the floor boundary and `omninav inspect`: the image as 8-bit grey, a 3x3 Sobel aperture,
// the L2 gradient norm, hysteresis thresholds `low` / `high`, each raised to keep noise out when
// the image is noisier than they were set for: the Sobel magnitude of noise alone (a Rayleigh
// variable of sqrt(12) x the noise sigma, image_noise_sigma in `noise_region`) exceeds the high
// threshold with probability 1e-4 and the low one with 4 %. With `valid` (CV_8UC1, same size),
// edges outside it are cleared. 255 = edge.
cv::Mat canny_edge_map(const cv::Mat& image, double low, double high, const cv::Mat& noise_region,
                       const cv::Mat& valid = {});

// The edge map without its 8-connected chains of fewer than `min_pixels` pixels.
cv::Mat without_short_chains(const cv::Mat& edges, int min_pixels);

}  // namespace omninav
