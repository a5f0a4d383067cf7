// Host side: the flight parameter table from a TOML file (config/params/).
// Unknown keys, wrong types and bad values are one line each:
// "FILE:LINE: key 'section.key': message".
#pragma once

#include "fsw/app/params.hpp"

#include <string>

namespace gpsatt::app::host {

struct ParamsFileResult {
  bool ok = false;
  std::string error;  // one line when !ok
};

// Reads FILE over the defaults already in *params.
ParamsFileResult load_params_file(const std::string& path, Params* params);

// The name of a parameter field, for the validator's message.
const char* param_field_name(ParamField f);

}  // namespace gpsatt::app::host
