#pragma once

#include <string>
#include <vector>

namespace omninav::fuzz {

// Small ROS 1 bags of a drive (images of image_size x image_size pixels, raw mono8, bgr8 and
// mono16, PNG and JPEG, each with odometry), as bytes: the bag target's seeds.
std::vector<std::string> bag_seeds(int image_size);

}  // namespace omninav::fuzz
