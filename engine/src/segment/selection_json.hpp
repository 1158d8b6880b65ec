// A selection object inside another JSON document (selection files, composition files).
#pragma once

#include <string>

#include "celkit/segment/select.hpp"
#include "core/json_read.hpp"
#include "core/json_write.hpp"

namespace celkit::segment {

// `path` is the JSON path of the object ("" at the top level), for the messages.
Selection selection_from_json(const json_read::json& j, const std::string& path);
// What selection_from_json reads back as `s` (keys it leaves at their defaults are not written).
json_write::ordered selection_to_json(const Selection& s);

}  // namespace celkit::segment
