#include "ros_bridge/node_main.h"

#include <csignal>
#include <exception>
#include <iostream>

#include "common/error.h"

namespace omninav::ros_bridge {
namespace {

std::atomic<bool> g_interrupted{false};
void on_signal(int) {
  g_interrupted = true;
}

}  // namespace

int run_node(int argc, char** argv, const char* name, int threads, const NodeBody& body) {
  ros::init(argc, argv, name, ros::init_options::NoSigintHandler);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    ros::NodeHandle nh, private_nh("~");
    ros::AsyncSpinner spinner(threads);
    spinner.start();
    const int status = body(nh, private_nh, g_interrupted);
    spinner.stop();
    ros::shutdown();
    return status;
  } catch (const InputError& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << name << ": internal error: " << e.what() << "\n";
    return 3;
  }
}

}  // namespace omninav::ros_bridge
