#include "common/atomic_write.h"

#include <unistd.h>

#include <fstream>

#include "common/error.h"

namespace omninav {
namespace fs = std::filesystem;

namespace {

fs::path temporary_for(const fs::path& target) {
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw_input_error(target.string(), 0, "", "output directory does not exist: " + dir.string());
  }
  std::string name = ".";  // appended piecewise: GCC 12 warns (-Wrestrict) on "." + string
  name += target.stem().string();
  name += ".tmp" + std::to_string(::getpid());
  name += target.extension().string();
  return dir / name;
}

}  // namespace

OutputBatch::~OutputBatch() {
  std::error_code ec;
  for (const auto& [tmp, target] : pending_) fs::remove(tmp, ec);
}

void OutputBatch::add(const fs::path& target, const Writer& write) {
  const fs::path tmp = temporary_for(target);
  pending_.emplace_back(tmp, target);  // removed by the destructor unless committed
  if (!write(tmp)) throw_input_error(target.string(), 0, "", "cannot write file");
}

void OutputBatch::add_text(const fs::path& target, const std::string& text) {
  add(target, [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.close();
    return static_cast<bool>(out);
  });
}

void OutputBatch::remove_stale(const fs::path& target) {
  stale_.push_back(target);
}

void OutputBatch::commit() {
  std::error_code ec;
  for (size_t i = 0; i < pending_.size(); ++i) {
    const auto [tmp, target] = pending_[i];
    fs::rename(tmp, target, ec);
    if (ec) {
      pending_.erase(pending_.begin(), pending_.begin() + static_cast<long>(i));  // landed
      throw_input_error(target.string(), 0, "", "cannot write file: " + ec.message());
    }
  }
  pending_.clear();
  for (const fs::path& f : stale_) fs::remove(f, ec);
  stale_.clear();
}

void write_file_atomically(const fs::path& target, const OutputBatch::Writer& write) {
  OutputBatch batch;
  batch.add(target, write);
  batch.commit();
}

void write_text_atomically(const fs::path& target, const std::string& text) {
  OutputBatch batch;
  batch.add_text(target, text);
  batch.commit();
}

}  // namespace omninav
