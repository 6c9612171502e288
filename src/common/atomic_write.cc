#include "common/atomic_write.h"

#include <unistd.h>

#include <fstream>

#include "common/error.h"

namespace omninav {

void write_file_atomically(const std::filesystem::path& target,
                           const std::function<bool(const std::filesystem::path& tmp)>& write) {
  namespace fs = std::filesystem;
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw_input_error(target.string(), 0, "", "output directory does not exist: " + dir.string());
  }
  std::string tmp_name = ".";  // appended piecewise: GCC 12 warns (-Wrestrict) on "." + string
  tmp_name += target.stem().string();
  tmp_name += ".tmp" + std::to_string(::getpid());
  tmp_name += target.extension().string();
  const fs::path tmp = dir / tmp_name;
  bool ok = false;
  try {
    ok = write(tmp);
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
  if (!ok) {
    fs::remove(tmp, ec);
    throw_input_error(target.string(), 0, "", "cannot write file");
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    const std::string why = ec.message();  // before remove() reuses ec
    fs::remove(tmp, ec);
    throw_input_error(target.string(), 0, "", "cannot write file: " + why);
  }
}

void write_text_atomically(const std::filesystem::path& target, const std::string& text) {
  write_file_atomically(target, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.close();
    return static_cast<bool>(out);
  });
}

}  // namespace omninav
