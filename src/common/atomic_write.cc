#include "common/atomic_write.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>

#include "common/error.h"

namespace omninav {
namespace fs = std::filesystem;

namespace {

// The paths a signal handler removes: live temporaries (unlink) and new directories (rmdir), as
// C strings the batches own; a slot is null when free. A batch beyond kSlots live paths is not
// cleaned up on a signal (it still is on every other exit).
constexpr int kSlots = 4096;
std::atomic<const char*> g_files[kSlots];
std::atomic<const char*> g_dirs[kSlots];

void enlist(std::atomic<const char*>* slots, const char* path) {
  for (int i = 0; i < kSlots; ++i) {
    const char* expected = nullptr;
    if (slots[i].compare_exchange_strong(expected, path)) return;
  }
}

void strike(std::atomic<const char*>* slots, const char* path) {
  for (int i = 0; i < kSlots; ++i) {
    const char* expected = path;
    if (slots[i].compare_exchange_strong(expected, nullptr)) return;
  }
}

extern "C" void remove_outputs_and_die(int signal_number) {
  for (int i = 0; i < kSlots; ++i) {
    if (const char* p = g_files[i].load()) ::unlink(p);
  }
  // Nested directories: each pass removes the innermost still there.
  for (int pass = 0; pass < 8; ++pass) {
    for (int i = 0; i < kSlots; ++i) {
      if (const char* p = g_dirs[i].load()) ::rmdir(p);
    }
  }
  std::signal(signal_number, SIG_DFL);
  std::raise(signal_number);
}

fs::path sibling(const fs::path& target, const char* kind) {
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::string name = ".";  // appended piecewise: GCC 12 warns (-Wrestrict) on "." + string
  name += target.stem().string();
  name += kind + std::to_string(::getpid());
  name += target.extension().string();
  return dir / name;
}

fs::path temporary_for(const fs::path& target) {
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw_input_error(target.string(), 0, "", "output directory does not exist: " + dir.string());
  }
  return sibling(target, ".tmp");
}

}  // namespace

// A path of the batch (a temporary and its target, or a directory made), its C string enlisted
// for the signal handler while it is live.
struct OutputBatch::Pending {
  Pending(fs::path tmp_path, fs::path target_path, std::atomic<const char*>* list)
      : tmp(std::move(tmp_path)), target(std::move(target_path)), text(tmp.string()), slots(list) {
    enlist(slots, text.c_str());
  }
  ~Pending() { release(); }
  void release() {
    if (slots) strike(slots, text.c_str());
    slots = nullptr;
  }
  fs::path tmp, target;
  std::string text;
  std::atomic<const char*>* slots;
};

OutputBatch::OutputBatch() = default;

OutputBatch::~OutputBatch() {
  std::error_code ec;
  for (const auto& p : pending_) fs::remove(p->tmp, ec);
  pending_.clear();
  if (committed_) return;
  for (auto it = made_.rbegin(); it != made_.rend(); ++it) fs::remove((*it)->tmp, ec);  // if empty
}

void OutputBatch::make_directories(const fs::path& dir) {
  std::error_code ec;
  std::vector<fs::path> missing;
  for (fs::path p = dir; !p.empty() && !fs::exists(fs::symlink_status(p, ec));
       p = p.parent_path()) {
    missing.push_back(p);
    if (p == p.parent_path()) break;
  }
  for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
    if (!fs::create_directory(*it, ec) && !fs::is_directory(*it, ec)) break;
    made_.push_back(std::make_unique<Pending>(*it, fs::path(), g_dirs));
  }
  if (!fs::is_directory(dir, ec)) {
    throw_input_error(dir.string(), 0, "", "cannot create directory");
  }
}

void OutputBatch::add(const fs::path& target, const Writer& write) {
  pending_.push_back(std::make_unique<Pending>(temporary_for(target), target, g_files));
  errno = 0;
  if (!write(pending_.back()->tmp)) {
    const int why = errno;  // the stream's failed write or close: ENOSPC on a full disk
    throw_input_error(target.string(), 0, "",
                      why ? "cannot write file: " + std::string(std::strerror(why))
                          : std::string("cannot write file"));
  }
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

void OutputBatch::put_back(const std::vector<fs::path>& placed) {
  std::error_code ec;
  for (const fs::path& target : placed) fs::remove(target, ec);
  for (const auto& p : pending_) {
    const fs::path backup = sibling(p->target, ".old");
    if (fs::exists(fs::symlink_status(backup, ec))) fs::rename(backup, p->target, ec);
  }
}

void OutputBatch::commit() {
  std::error_code ec;
  // Refused before anything is touched: a directory where a file goes.
  for (const auto& p : pending_) {
    if (fs::is_directory(fs::symlink_status(p->target, ec))) {
      throw_input_error(p->target.string(), 0, "", "cannot write file: it is a directory");
    }
  }
  // The earlier files aside, then the new ones in; any failure puts the earlier ones back.
  for (const auto& p : pending_) {
    if (!fs::exists(fs::symlink_status(p->target, ec))) continue;
    fs::rename(p->target, sibling(p->target, ".old"), ec);
    if (ec) {
      const std::string why = ec.message();
      put_back({});
      throw_input_error(p->target.string(), 0, "", "cannot replace file: " + why);
    }
  }
  std::vector<fs::path> placed;
  for (const auto& p : pending_) {
    fs::rename(p->tmp, p->target, ec);
    if (ec) {
      const std::string why = ec.message();
      put_back(placed);
      throw_input_error(p->target.string(), 0, "", "cannot write file: " + why);
    }
    placed.push_back(p->target);
  }
  for (const auto& p : pending_) fs::remove(sibling(p->target, ".old"), ec);
  pending_.clear();
  for (const fs::path& f : stale_) fs::remove(f, ec);
  stale_.clear();
  for (const auto& d : made_) d->release();
  committed_ = true;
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

void remove_outputs_on_signals() {
  struct sigaction action {};
  action.sa_handler = remove_outputs_and_die;
  sigemptyset(&action.sa_mask);
  for (const int s : {SIGINT, SIGTERM, SIGHUP}) sigaction(s, &action, nullptr);
}

}  // namespace omninav
