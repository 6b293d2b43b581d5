// The world def as HDF5 attributes; see def_attributes.h.
#include "io/def_attributes.h"

#include <cstdint>

#include "io/h5.h"
#include "sim/integrators.h"

namespace tofu::h5 {

std::vector<DefAttribute> def_attributes(const tofu_world_def& d) {
  const tofu_material& m = d.material;
  const auto number = [](const char* name, const char* units, double v, bool solid = false) {
    return DefAttribute{name, units, 1, {v, 0, 0}, false, solid};
  };
  const auto integer = [](const char* name, double v, bool solid = false) {
    return DefAttribute{name, "", 1, {v, 0, 0}, true, solid};
  };
  return {number("material.total_mass", "kg", m.total_mass),
          number("material.spring_k", "N/m", m.spring_k),
          number("material.damping_alpha", "1/s", m.damping_alpha),
          number("material.stretch_limit", "", m.stretch_limit),
          number("material.friction_static", "", m.friction_static),
          number("material.friction_dynamic", "", m.friction_dynamic),
          integer("material.model", double(m.model), true),
          number("material.density", "kg/m^3", m.density, true),
          number("material.youngs_modulus", "Pa", m.youngs_modulus, true),
          number("material.poisson_ratio", "", m.poisson_ratio, true),
          number("material.viscosity", "Pa s", m.viscosity, true),
          number("material.fracture_strain", "", m.fracture_strain, true),
          number("material.crush_strain", "", m.crush_strain, true),
          number("material.absolute_damping", "1/s", m.absolute_damping, true),
          number("material.fracture_length", "m", m.fracture_length, true),
          number("time_step", "s", d.time_step),
          integer("substeps", double(d.substeps)),
          integer("integrator", double(d.integrator)),
          DefAttribute{"gravity", "m/s^2", 3, {d.gravity[0], d.gravity[1], d.gravity[2]}, false, false},
          number("ground_height", "m", d.ground_height),
          integer("force_filter_window", double(d.force_filter_window)),
          integer("features", double(d.features)),
          integer("solver_iterations", double(d.solver_iterations)),
          number("solver_tolerance", "", d.solver_tolerance),
          // The guard was always on before checkpoint format 4.
          DefAttribute{"guard", "", 1, {double(d.guard), 0, 0}, true, false, 4, 1.0}};
}

void write_def_attributes(hid_t obj, const tofu_world_def& d,
                          const std::vector<std::pair<std::string, std::string>>& more_units) {
  std::string units = "{";
  const auto unit = [&units](const std::string& name, const std::string& u) {
    units += (units.size() > 1 ? ", \"" : "\"") + name + "\": \"" + u + "\"";
  };
  for (const DefAttribute& a : def_attributes(d)) {
    if (a.integer) {
      const int64_t v = int64_t(a.value[0]);
      write_attr<int64_t>(obj, a.name, v);
    } else {
      write_attr<double>(obj, a.name, a.value, a.count);
    }
    if (*a.units) unit(a.name, a.units);
  }
  write_attr_string(obj, "material.model_name", model_name(d.material.model));
  write_attr_string(obj, "integrator_name", integrator_name(int32_t(d.integrator)));
  write_attr_string(obj, "feature_names", feature_names(d.features));
  for (const auto& [name, u] : more_units) unit(name, u);
  write_attr_string(obj, "attribute_units", units + "}");
}

std::string legacy_checkpoint_name(const DefAttribute& a, unsigned component) {
  std::string n = std::string("def.") + a.name;
  if (a.count > 1) n += "[" + std::to_string(component) + "]";
  return n;
}

const char* integrator_name(int32_t i) {
  const Integrator* row = find_integrator(i);
  return row ? row->name : "unknown";
}

std::string feature_names(uint32_t f) {
  const std::pair<uint32_t, const char*> bits[] = {{TOFU_FEATURE_CUTTING, "cutting"},
                                                   {TOFU_FEATURE_FRICTION, "friction"},
                                                   {TOFU_FEATURE_GROUND, "ground"},
                                                   {TOFU_FEATURE_ENERGY, "energy"},
                                                   {TOFU_FEATURE_RENDER_GEOMETRY, "render_geometry"}};
  std::string out;
  for (const auto& [bit, name] : bits)
    if (f & bit) out += (out.empty() ? "" : ",") + std::string(name);
  return out;
}

const char* model_name(int32_t model) {
  return model == TOFU_MODEL_PAPER ? "paper" : model == TOFU_MODEL_SOLID ? "solid" : "unknown";
}

}  // namespace tofu::h5
