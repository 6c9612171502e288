#pragma once

#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "camera/camera.h"
#include "pipeline/drive_legs.h"

namespace omninav {

// The topics of a drive in a bag; an empty name picks the bag's only topic of its kind.
struct BagTopics {
  std::string images;         // sensor_msgs/Image or sensor_msgs/CompressedImage
  std::string odometry;       // nav_msgs/Odometry
  bool read_odometry = true;  // false: odometry is not looked for (legs cut by frame count)
};

// A recorded drive in a ROS 1 bag, read without a ROS master: the time stamps of one image
// topic's messages, the planar odometry of one odometry topic, and the images themselves on
// demand, so that a long bag is never held in memory whole. This header includes no ROS header.
class DriveBag {
 public:
  // Opens `file` and reads its images' time stamps (the header's; the record time when the
  // header's is zero) and its odometry (x, y and yaw of the pose). Every problem is an InputError
  // naming the file: missing ("bag file"), not a bag or damaged; a topic that is not in the bag
  // with the right type, or several candidates and none chosen ("image topic", "odometry topic",
  // listing the candidates); an image topic without messages; raw images of another size than
  // the camera's (checked on every message's header) or one in an encoding that does not convert
  // to 8-bit grey (checked on the first image, which is decoded); compressed images whose bytes
  // are damaged (image_bytes_problem). A compressed image's size is checked on the first one here
  // and on every one when read_images decodes it.
  DriveBag(const std::filesystem::path& file, const BagTopics& topics, const Camera& camera);
  ~DriveBag();
  DriveBag(const DriveBag&) = delete;
  DriveBag& operator=(const DriveBag&) = delete;

  const std::string& image_topic() const;
  const std::string& odometry_topic() const;  // "" when not read or the bag has none
  // Per image message, in the bag's order: its stamp, and the stamp as text with nanoseconds
  // ("1700000000.123456789"), which names the image in reports.
  const std::vector<double>& image_stamps_s() const;
  const std::vector<std::string>& image_names() const;
  const std::vector<OdometrySample>& odometry() const;

  // The images at `indices` (into image_stamps_s), decoded to 8-bit grey, in the order given.
  // An image that does not decode or has another size than the camera's is an InputError.
  std::vector<cv::Mat> read_images(const std::vector<int>& indices) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace omninav
