#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace omninav {

// Output files written all or nothing. add() has `write` fill a temporary beside the target
// (same extension, so that image encoders pick the format); commit() renames every temporary
// onto its target and removes the files named by remove_stale(). A failed write (`write`
// returning false or throwing) throws an InputError naming the target, and the batch's
// temporaries are removed when it is destroyed uncommitted: no target is touched, so a run that
// fails half-way never leaves new files beside an earlier run's.
class OutputBatch {
 public:
  using Writer = std::function<bool(const std::filesystem::path& tmp)>;

  OutputBatch() = default;
  OutputBatch(const OutputBatch&) = delete;
  OutputBatch& operator=(const OutputBatch&) = delete;
  ~OutputBatch();

  void add(const std::filesystem::path& target, const Writer& write);
  void add_text(const std::filesystem::path& target, const std::string& text);
  // A file an earlier run may have left that this one does not write (it would look current).
  void remove_stale(const std::filesystem::path& target);
  void commit();

 private:
  std::vector<std::pair<std::filesystem::path, std::filesystem::path>> pending_;  // tmp, target
  std::vector<std::filesystem::path> stale_;
};

// One file, through a batch of one.
void write_file_atomically(const std::filesystem::path& target, const OutputBatch::Writer& write);
void write_text_atomically(const std::filesystem::path& target, const std::string& text);

}  // namespace omninav
