// The one check of a tofu_world_def (world_api.cpp): tofu_world_create runs
// it, and so does a scene file's reader (scene/scene_parse.cpp), which names
// its own key ("material.youngs_modulus: must be > 0 Pa, got -1") where the
// C API names the def's field ("material.youngs_modulus must be > 0 Pa, ...").
#pragma once

#include <string>

#include "tofu/tofu.h"

namespace tofu {

struct DefProblem {
  std::string field;  // the def's field: "material.spring_k", "time_step", "gravity"
  std::string rule;   // what is wrong, to follow the field: "must be > 0 N/m, got -1"
};

// TOFU_OK, or TOFU_E_INVALID_ARGUMENT with *why filled (tofu_last_error() untouched).
tofu_status check_world_def(const tofu_world_def& def, DefProblem* why);

}  // namespace tofu
