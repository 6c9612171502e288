#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace omninav {

// A command's output files written all or nothing. add() has `write` fill a temporary beside the
// target (same extension, so that image encoders pick the format); make_directories() makes the
// folders they go in. commit() puts every file in place together: it refuses before touching
// anything when a target is a directory, moves the earlier files aside, renames the temporaries
// onto the targets, and on any failure puts the earlier files back, so that the folder holds the
// earlier run's files or this one's, never a mix; then it removes the earlier files and those
// named by remove_stale(). A failed write (`write` returning false or throwing) throws an
// InputError naming the target. Destroyed uncommitted (a failure, an exception), the batch
// removes its temporaries and the directories it made (when empty): a run that fails half-way
// leaves no trace.
//
// With remove_outputs_on_signals() installed, SIGINT, SIGTERM and SIGHUP remove every live
// batch's temporaries and new directories before the process dies of the signal.
class OutputBatch {
 public:
  using Writer = std::function<bool(const std::filesystem::path& tmp)>;

  OutputBatch();
  OutputBatch(const OutputBatch&) = delete;
  OutputBatch& operator=(const OutputBatch&) = delete;
  ~OutputBatch();

  // Makes `dir` and its missing parents; InputError naming `dir` when it cannot be a directory.
  void make_directories(const std::filesystem::path& dir);
  void add(const std::filesystem::path& target, const Writer& write);
  void add_text(const std::filesystem::path& target, const std::string& text);
  // A file an earlier run may have left that this one does not write (it would look current).
  void remove_stale(const std::filesystem::path& target);
  void commit();

 private:
  struct Pending;
  void put_back(const std::vector<std::filesystem::path>& placed);
  std::vector<std::unique_ptr<Pending>> pending_;
  std::vector<std::filesystem::path> stale_;
  std::vector<std::unique_ptr<Pending>> made_;  // directories made, outermost first
  bool committed_ = false;
};

// One file, through a batch of one.
void write_file_atomically(const std::filesystem::path& target, const OutputBatch::Writer& write);
void write_text_atomically(const std::filesystem::path& target, const std::string& text);

// Installs the handlers for SIGINT, SIGTERM and SIGHUP that remove the live batches' temporaries
// and new directories, then die of the signal as without them. Once, by a program's main (the
// CLI's); a library never installs signal handlers.
void remove_outputs_on_signals();

}  // namespace omninav
