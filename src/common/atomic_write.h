#pragma once

#include <filesystem>
#include <functional>
#include <string>

namespace omninav {

// Writes `target` without ever leaving a half-written file behind: `write` is given a temporary
// path in the same directory (same extension, so image encoders pick the right format), and the
// temporary file is renamed onto `target` only when `write` returns true. On failure or exception
// the temporary file is removed and an InputError naming `target` is thrown.
void write_file_atomically(const std::filesystem::path& target,
                           const std::function<bool(const std::filesystem::path& tmp)>& write);

void write_text_atomically(const std::filesystem::path& target, const std::string& text);

}  // namespace omninav
