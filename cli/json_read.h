#pragma once
// The JSON reader (report/json_read.h) under the names the commands use.

#include "report/json_read.h"

namespace cli {

using report::Json;
using report::JsonError;
using report::kMaxJsonDepth;
using report::kMaxJsonValues;
using report::parse_json;
using report::parse_json_file;

}  // namespace cli
