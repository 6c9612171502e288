#pragma once

#include <ros/ros.h>

#include <atomic>
#include <functional>

namespace omninav::ros_bridge {

using NodeBody =
    std::function<int(ros::NodeHandle& nh, ros::NodeHandle& private_nh, const std::atomic<bool>&)>;

// The main() of an omninav node named `name`: ros::init without ROS's own SIGINT handler (SIGINT
// and SIGTERM set the flag `body` gets instead, so that the node stops its robot before it goes),
// an AsyncSpinner of `threads` for the callbacks, then `body` on the main thread. Returns body's
// exit status; 2 after an InputError (a bad parameter), 3 after any other exception, with one line
// on stderr.
int run_node(int argc, char** argv, const char* name, int threads, const NodeBody& body);

}  // namespace omninav::ros_bridge
