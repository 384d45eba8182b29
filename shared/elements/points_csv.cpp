// Reading `x,y,z` CSV points (header: elements/points_csv.h).
#include "elements/points_csv.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace bf {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

}  // namespace

Result<std::vector<Eigen::Vector3d>> parsePointsCsv(std::string_view text, const std::string& path) {
  using R = Result<std::vector<Eigen::Vector3d>>;
  std::vector<Eigen::Vector3d> out;
  size_t line = 0, at = 0;
  bool header = false;
  while (at < text.size()) {
    size_t end = text.find('\n', at);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view raw = trim(text.substr(at, end - at));
    at = end + 1;
    ++line;
    if (raw.empty()) continue;
    const std::string where = path + ": line " + std::to_string(line) + ": ";
    const size_t fields = static_cast<size_t>(std::count(raw.begin(), raw.end(), ',')) + 1;
    if (fields != 3) {
      if (!header) return R::fail(where + "expected the header x,y,z");
      return R::fail(where + "expected 3 fields, got " + std::to_string(fields));
    }
    std::string_view field[3];
    const size_t c1 = raw.find(','), c2 = raw.find(',', c1 + 1);
    field[0] = trim(raw.substr(0, c1));
    field[1] = trim(raw.substr(c1 + 1, c2 - c1 - 1));
    field[2] = trim(raw.substr(c2 + 1));
    if (!header) {
      if (field[0] != "x" || field[1] != "y" || field[2] != "z")
        return R::fail(where + "expected the header x,y,z");
      header = true;
      continue;
    }
    Eigen::Vector3d p;
    for (int c = 0; c < 3; ++c) {
      const std::string f(field[c]);
      char* stop = nullptr;
      errno = 0;
      const double d = std::strtod(f.c_str(), &stop);
      if (f.empty() || *stop != 0 || !std::isfinite(d) || errno == ERANGE)
        return R::fail(where + "field " + std::to_string(c + 1) + " '" + f + "' is not a finite number");
      p[c] = d;
    }
    out.push_back(p);
  }
  if (!header) return R::fail(path + ": line 1: expected the header x,y,z");
  return out;
}

}  // namespace bf
