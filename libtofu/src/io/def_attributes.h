// The world def as HDF5 attributes, under the same names in recordings and
// checkpoints: the field paths of tofu_world_def, as C and Python spell them
// (the scene file's material.* keys are the same), e.g. material.spring_k,
// time_step; a vector is one attribute of 3 values (gravity); integers are
// int64. The enum and the bits are also written as words (integrator_name,
// feature_names, material.model_name), and the units of every attribute as
// one JSON object, attribute_units ({"material.spring_k": "N/m", ...}).
#pragma once

#include <hdf5.h>

#include <string>
#include <utility>
#include <vector>

#include "tofu/tofu.h"

namespace tofu::h5 {

struct DefAttribute {
  const char* name;   // the field path: "material.spring_k", "gravity"
  const char* units;  // "N/m"; "" for a number without units
  unsigned count;     // 1, or 3 for a vector
  double value[3];
  bool integer;       // stored as int64 (counts, the enum, the bits)
  bool solid;         // a field of the solid model, absent from a paper model's format-1 checkpoint
  unsigned since = 1;  // the checkpoint format that first saved it
  double before = 0;   // its value in every world of the formats before
};

// Every field of the def that changes the results (not `threads`: any
// number gives the same bits), in the order they are written.
std::vector<DefAttribute> def_attributes(const tofu_world_def& d);

// Writes def_attributes(d), the words, and attribute_units (with
// more_units, the units of the file's other attributes, added).
void write_def_attributes(hid_t obj, const tofu_world_def& d,
                          const std::vector<std::pair<std::string, std::string>>& more_units);

// Checkpoint formats 1 and 2 wrote every field as a double named
// "def." + the path, a vector's components as "def.gravity[0]" ...
std::string legacy_checkpoint_name(const DefAttribute& a, unsigned component);

const char* integrator_name(int32_t integrator);
std::string feature_names(uint32_t features);  // "cutting,friction,..."
const char* model_name(int32_t model);

}  // namespace tofu::h5
