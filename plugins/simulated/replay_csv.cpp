#include "replay_csv.h"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "json_config.h"

namespace tofu_sim {

namespace {

// Splits on commas and parses every field as a finite double.
bool parse_row(const std::string& line, std::vector<double>* values) {
  values->clear();
  std::stringstream ss(line);
  std::string field;
  while (std::getline(ss, field, ',')) {
    const char* begin = field.c_str();
    char* end = nullptr;
    errno = 0;
    double v = std::strtod(begin, &end);
    while (end && (*end == ' ' || *end == '\t' || *end == '\r')) ++end;
    if (end == begin || *end != '\0' || errno == ERANGE || !std::isfinite(v)) return false;
    values->push_back(v);
  }
  return true;
}

}  // namespace

std::vector<Waypoint> read_replay_csv(const std::string& path, double speed) {
  std::ifstream in(path);
  if (!in)
    throw ConfigError(TOFU_E_IO, "cannot open replay file '" + path + "': " + std::strerror(errno));
  std::vector<Waypoint> points;
  std::vector<double> v;
  std::string line;
  int number = 0;
  bool first_content = true;
  while (std::getline(in, line)) {
    ++number;
    size_t start = line.find_first_not_of(" \t\r");
    if (start == std::string::npos || line[start] == '#') continue;
    bool ok = parse_row(line, &v);
    if (!ok && first_content) {  // a header such as "t,x,y,z"
      first_content = false;
      continue;
    }
    first_content = false;
    const std::string where = path + ":" + std::to_string(number);
    if (!ok) throw ConfigError(TOFU_E_PARSE, where + ": not a row of finite numbers");
    if (v.size() != 4 && v.size() != 8)
      throw ConfigError(TOFU_E_PARSE, where + ": expected 4 (t,x,y,z) or 8 (t,x,y,z,qw,qx,qy,qz) "
                                              "columns, got " + std::to_string(v.size()));
    Waypoint w;
    w.t = v[0];
    for (int i = 0; i < 3; ++i) w.position[i] = v[1 + i];
    if (v.size() == 8) {
      for (int i = 0; i < 4; ++i) w.orientation[i] = v[4 + i];
      double n = v[4] * v[4] + v[5] * v[5] + v[6] * v[6] + v[7] * v[7];
      if (!(n > 1e-12)) throw ConfigError(TOFU_E_PARSE, where + ": zero quaternion");
    }
    if (!points.empty() && w.t < points.back().t)
      throw ConfigError(TOFU_E_PARSE, where + ": time goes backwards");
    points.push_back(w);
  }
  if (points.empty()) throw ConfigError(TOFU_E_PARSE, "replay file '" + path + "' has no rows");
  const double t0 = points.front().t;
  for (Waypoint& w : points) w.t = (w.t - t0) / speed;
  return points;
}

}  // namespace tofu_sim
