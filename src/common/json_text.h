#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace omninav {

// A JSON document as the files omninav writes hold it: indented by 2, ending in a newline. Bytes
// that are not UTF-8 (an image file name from a foreign file system) become U+FFFD rather than
// an exception half-way through a run.
inline std::string json_text(const nlohmann::json& doc) {
  return doc.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

}  // namespace omninav
