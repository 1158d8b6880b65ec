// A selection object inside another JSON document (selection files, composition files).
#pragma once

#include <string>

#include "celkit/segment/select.hpp"
#include "core/json_read.hpp"

namespace celkit::segment {

// `path` is the JSON path of the object ("" at the top level), for the messages.
Selection selection_from_json(const json_read::json& j, const std::string& path);

}  // namespace celkit::segment
