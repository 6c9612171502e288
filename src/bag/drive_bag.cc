#include "bag/drive_bag.h"

#include <console_bridge/console.h>
#include <fcntl.h>
#include <nav_msgs/Odometry.h>
#include <ros/time.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "camera/image.h"
#include "common/error.h"
#include "ros_bridge/messages.h"

namespace omninav {
namespace {

constexpr const char* kImageType = "sensor_msgs/Image";
constexpr const char* kCompressedType = "sensor_msgs/CompressedImage";
constexpr const char* kOdometryType = "nav_msgs/Odometry";
constexpr double kMaxOdometryM = 1e6;

std::string stamp_text(const ros::Time& t) {
  char text[32];
  std::snprintf(text, sizeof text, "%u.%09u", t.sec, t.nsec);
  return text;
}

std::string joined(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& n : names) text += (text.empty() ? "" : ", ") + n;
  return text;
}

// The topic of the wanted kind: `chosen` if the bag has it with one of `types`, else the bag's
// only topic of those types; "" when the bag has none and none was chosen.
std::string pick_topic(const std::map<std::string, std::string>& topic_types,
                       const std::vector<std::string>& types, const std::string& chosen,
                       const std::string& file, const std::string& field, const std::string& kind) {
  std::vector<std::string> candidates;
  for (const auto& [topic, type] : topic_types) {
    if (std::find(types.begin(), types.end(), type) != types.end()) candidates.push_back(topic);
  }
  const std::string listed = candidates.empty() ? "none" : joined(candidates);
  if (!chosen.empty()) {
    if (std::find(candidates.begin(), candidates.end(), chosen) != candidates.end()) return chosen;
    const auto found = topic_types.find(chosen);
    throw_input_error(
        file, 0, field,
        found == topic_types.end()
            ? "no topic '" + chosen + "' in the bag (" + kind + " topics: " + listed + ")"
            : "topic '" + chosen + "' is " + found->second + ", not " + joined(types) + " (" +
                  kind + " topics: " + listed + ")");
  }
  if (candidates.size() > 1) {
    throw_input_error(file, 0, field,
                      "the bag has " + std::to_string(candidates.size()) + " " + kind +
                          " topics (" + listed + "); choose one");
  }
  return candidates.empty() ? "" : candidates.front();
}

// The heading of an orientation: its rotation about z (the quaternion need not be normalised).
double yaw_of(const geometry_msgs::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), q.w * q.w + q.x * q.x - q.y * q.y - q.z * q.z);
}

// Runs `read` in a forked child first (its stderr to /dev/null): when it does not end as `read`
// returning or throwing would, exit status 0 (a crash inside a library that trusts the file's
// sizes: a signal, or a crash handler's or a sanitizer's exit), an InputError naming `file`;
// otherwise (an error the caller's own reading reports, success) the caller goes on.
template <typename Read>
void read_in_child_first(const std::string& file, Read&& read) {
  std::fflush(nullptr);
  const pid_t child = ::fork();
  if (child < 0) return;  // no process to spare: read in place, as without the guard
  if (child == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    if (null >= 0) ::dup2(null, 2);
    try {
      read();
    } catch (...) {
    }
    ::_exit(0);
  }
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return;
  throw_input_error(file, 0, "",
                    "damaged ROS 1 bag: reading its messages crashed the bag reader (" +
                        (WIFSIGNALED(status) ? "signal " + std::to_string(WTERMSIG(status))
                                             : "exit " + std::to_string(WEXITSTATUS(status))) +
                        ")");
}

}  // namespace

struct DriveBag::Impl {
  std::string file;
  int width_px = 0, height_px = 0;
  rosbag::Bag bag;
  std::string image_topic, image_type, odometry_topic;
  std::vector<double> stamps_s;
  std::vector<std::string> names;
  std::vector<OdometrySample> odometry;

  // Opens the bag and reads its image stamps and odometry (DriveBag's constructor).
  void read(const BagTopics& topics);

  [[noreturn]] void damaged(const std::exception& e) const {
    throw_input_error(file, 0, "", std::string("not a readable ROS 1 bag: ") + e.what());
  }

  std::string image_name(size_t index) const {
    return file + ": " + image_topic + " image " + std::to_string(index) + " (stamp " +
           names[index] + ")";
  }

  void check_size(size_t index, uint32_t width, uint32_t height) const {
    if (static_cast<int>(width) == width_px && static_cast<int>(height) == height_px) return;
    throw_input_error(image_name(index), 0, "",
                      "image is " + std::to_string(width) + "x" + std::to_string(height) +
                          " but the calibration's image.width x image.height is " +
                          std::to_string(width_px) + "x" + std::to_string(height_px));
  }

  // A raw image's size, and data enough for it (cv_bridge would read past a short buffer).
  void check_raw(size_t index, const sensor_msgs::Image& msg) const {
    check_size(index, msg.width, msg.height);
    if (msg.data.size() < static_cast<size_t>(msg.step) * msg.height) {
      throw_input_error(image_name(index), 0, "",
                        "has " + std::to_string(msg.data.size()) + " bytes of data, less than " +
                            "its step x height (" + std::to_string(msg.step) + " x " +
                            std::to_string(msg.height) + ")");
    }
  }

  cv::Mat decode(const rosbag::MessageInstance& m, size_t index) const {
    cv::Mat grey;
    if (image_type == kCompressedType) {
      const auto msg = m.instantiate<sensor_msgs::CompressedImage>();
      if (!msg) throw_input_error(image_name(index), 0, "", "cannot read the message");
      const std::string_view bytes(reinterpret_cast<const char*>(msg->data.data()),
                                   msg->data.size());
      grey = decode_grey_image(bytes, image_name(index));
    } else {
      const auto msg = m.instantiate<sensor_msgs::Image>();
      if (!msg) throw_input_error(image_name(index), 0, "", "cannot read the message");
      check_raw(index, *msg);
      grey = ros_bridge::grey_image(*msg, image_name(index));
    }
    check_size(index, static_cast<uint32_t>(grey.cols), static_cast<uint32_t>(grey.rows));
    return grey;
  }
};

DriveBag::DriveBag(const std::filesystem::path& file, const BagTopics& topics, const Camera& camera)
    : impl_(std::make_unique<Impl>()) {
  Impl& d = *impl_;
  d.file = file.string();
  d.width_px = camera.width_px();
  d.height_px = camera.height_px();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw_input_error(d.file, 0, "bag file", "not a file");
  ros::Time::init();  // rosbag reads ros::Time; without a master it must be told to use the wall
  // rosbag's reader prints its own complaints (console_bridge: "Received an invalid TCPROS
  // header") before throwing; the exception becomes omninav's one line, so they are silenced.
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);
  // rosbag trusts a record's sizes: a damaged one reads past its chunk and crashes the process
  // (a fuzzed odometry record did, in Bag::instantiateBuffer). The messages are read first in a
  // child process, which dies alone; its death is the bag's error.
  read_in_child_first(d.file, [&] {
    Impl probe;
    probe.file = d.file;
    probe.width_px = d.width_px;
    probe.height_px = d.height_px;
    probe.read(topics);
  });
  d.read(topics);
}

void DriveBag::Impl::read(const BagTopics& topics) {
  Impl& d = *this;
  try {
    d.bag.open(d.file, rosbag::bagmode::Read);
    std::map<std::string, std::string> topic_types;
    rosbag::View all(d.bag);
    for (const rosbag::ConnectionInfo* c : all.getConnections())
      topic_types.emplace(c->topic, c->datatype);
    d.image_topic = pick_topic(topic_types, {kImageType, kCompressedType}, topics.images, d.file,
                               "image topic", "image");
    if (d.image_topic.empty()) {
      throw_input_error(d.file, 0, "",
                        std::string("no ") + kImageType + " or " + kCompressedType + " topic");
    }
    d.image_type = topic_types.at(d.image_topic);
    if (topics.read_odometry) {
      d.odometry_topic = pick_topic(topic_types, {kOdometryType}, topics.odometry, d.file,
                                    "odometry topic", "odometry");
    }

    rosbag::View images(d.bag, rosbag::TopicQuery(d.image_topic));
    for (const rosbag::MessageInstance& m : images) {
      const size_t index = d.stamps_s.size();
      const auto record_stamp = [&](const std_msgs::Header& header) {
        const ros::Time stamp = header.stamp.isZero() ? m.getTime() : header.stamp;
        d.stamps_s.push_back(stamp.toSec());
        d.names.push_back(stamp_text(stamp));
      };
      if (d.image_type == kImageType) {
        const auto msg = m.instantiate<sensor_msgs::Image>();
        if (!msg) throw_input_error(d.file, 0, d.image_topic, "cannot read an image message");
        record_stamp(msg->header);
        d.check_raw(index, *msg);
      } else {
        const auto msg = m.instantiate<sensor_msgs::CompressedImage>();
        if (!msg) throw_input_error(d.file, 0, d.image_topic, "cannot read an image message");
        record_stamp(msg->header);
        // A damaged file's structure (a truncated PNG, a JPEG without its end) is cheap to check
        // here, before any work; its size and content are known only once it is decoded.
        const std::string problem = image_bytes_problem(
            std::string_view(reinterpret_cast<const char*>(msg->data.data()), msg->data.size()));
        if (!problem.empty()) throw_input_error(d.image_name(index), 0, "", problem);
      }
      if (index == 0) d.decode(m, 0);  // the encoding, and a compressed image's size
    }
    if (d.stamps_s.empty()) throw_input_error(d.file, 0, d.image_topic, "no messages");

    if (!d.odometry_topic.empty()) {
      rosbag::View odometry(d.bag, rosbag::TopicQuery(d.odometry_topic));
      for (const rosbag::MessageInstance& m : odometry) {
        const auto msg = m.instantiate<nav_msgs::Odometry>();
        if (!msg) throw_input_error(d.file, 0, d.odometry_topic, "cannot read an odometry message");
        const ros::Time stamp = msg->header.stamp.isZero() ? m.getTime() : msg->header.stamp;
        const geometry_msgs::Pose& pose = msg->pose.pose;
        const OdometrySample sample{stamp.toSec(), pose.position.x, pose.position.y,
                                    yaw_of(pose.orientation)};
        const geometry_msgs::Quaternion& q = pose.orientation;
        const double norm = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
        // A zero quaternion: a publisher that never set the orientation, so no heading.
        if (!std::isfinite(sample.x_m) || !std::isfinite(sample.y_m) || !(norm > 1e-6) ||
            !std::isfinite(norm)) {
          throw_input_error(d.file, 0, d.odometry_topic,
                            "odometry message " + std::to_string(d.odometry.size()) + " (stamp " +
                                stamp_text(stamp) + ") has no valid pose (position " +
                                std::to_string(sample.x_m) + ", " + std::to_string(sample.y_m) +
                                ", orientation of norm " + std::to_string(norm) + ")");
        }
        // A drive's odometry stays within kMaxOdometryM of its origin (1e300 m made a leg of
        // 2.5e300 m, processed).
        if (std::max(std::abs(sample.x_m), std::abs(sample.y_m)) > kMaxOdometryM) {
          std::ostringstream what;
          what << "odometry message " << d.odometry.size() << " (stamp " << stamp_text(stamp)
               << ") lies at (" << sample.x_m << ", " << sample.y_m << "), beyond " << kMaxOdometryM
               << " m of the origin";
          throw_input_error(d.file, 0, d.odometry_topic, what.str());
        }
        d.odometry.push_back(sample);
      }
    }
  } catch (const rosbag::BagException& e) {
    d.damaged(e);
  } catch (const ros::Exception& e) {
    d.damaged(e);
  }
}

DriveBag::~DriveBag() = default;

const std::string& DriveBag::image_topic() const {
  return impl_->image_topic;
}
const std::string& DriveBag::odometry_topic() const {
  return impl_->odometry_topic;
}
const std::vector<double>& DriveBag::image_stamps_s() const {
  return impl_->stamps_s;
}
const std::vector<std::string>& DriveBag::image_names() const {
  return impl_->names;
}
const std::vector<OdometrySample>& DriveBag::odometry() const {
  return impl_->odometry;
}

std::vector<cv::Mat> DriveBag::read_images(const std::vector<int>& indices) const {
  const Impl& d = *impl_;
  std::vector<cv::Mat> images(indices.size());
  std::map<int, std::vector<size_t>> wanted;  // message index -> places in `images`
  for (size_t k = 0; k < indices.size(); ++k) wanted[indices[k]].push_back(k);
  if (wanted.empty()) return images;
  try {
    // The view walks the bag's index; only the wanted messages are read and decoded.
    rosbag::View view(d.bag, rosbag::TopicQuery(d.image_topic));
    int index = 0;
    for (auto it = view.begin(); it != view.end() && index <= wanted.rbegin()->first;
         ++it, ++index) {
      const auto w = wanted.find(index);
      if (w == wanted.end()) continue;
      const cv::Mat grey = d.decode(*it, static_cast<size_t>(index));
      for (size_t k : w->second) images[k] = grey;
    }
  } catch (const rosbag::BagException& e) {
    d.damaged(e);
  } catch (const ros::Exception& e) {
    d.damaged(e);
  }
  for (size_t k = 0; k < indices.size(); ++k) {
    if (images[k].empty()) {
      throw_input_error(d.file, 0, d.image_topic,
                        "no image " + std::to_string(indices[k]) + " in the bag");
    }
  }
  return images;
}

}  // namespace omninav
