// GRID.json and PTS.json readers (see header).
#include "splines/fit_input_json.h"

#include <cmath>
#include <utility>

#include "core/json.h"

namespace bf {
namespace {

std::string at(const std::string& path, const std::string& place, const std::string& problem) {
  return path + ": " + place + ": " + problem;
}

Result<Json> topLevel(std::string_view text, const std::string& path) {
  auto json = parseJson(text);
  if (!json) return Result<Json>::fail(path + ": " + json.message());
  if (!json->isObject()) return Result<Json>::fail(path + ": the top level must be a JSON object");
  return json;
}

Result<std::vector<double>> numberArray(const Json& j, const std::string& path, const std::string& place) {
  if (!j.isArray()) return Result<std::vector<double>>::fail(at(path, place, "expected an array of numbers"));
  std::vector<double> out;
  for (size_t i = 0; i < j.size(); ++i) {
    if (!j[i].isNumber() || !std::isfinite(j[i].asNumber()))
      return Result<std::vector<double>>::fail(at(path, place + "[" + std::to_string(i) + "]", "expected a finite number"));
    out.push_back(j[i].asNumber());
  }
  return out;
}

// One data value: a number (d = 1) or an array of d numbers; dim is fixed by the first value.
Status appendValue(const Json& j, const std::string& path, const std::string& place, int& dim, std::vector<double>& out) {
  if (j.isNumber()) {
    if (dim == 0) dim = 1;
    if (dim != 1) return Status::fail(at(path, place, "expected an array of " + std::to_string(dim) + " numbers"));
    if (!std::isfinite(j.asNumber())) return Status::fail(at(path, place, "expected a finite number"));
    out.push_back(j.asNumber());
    return Status::ok();
  }
  if (!j.isArray() || j.size() == 0) return Status::fail(at(path, place, "expected a number or an array of numbers"));
  if (dim == 0) dim = static_cast<int>(j.size());
  if (static_cast<int>(j.size()) != dim)
    return Status::fail(at(path, place, "has " + std::to_string(j.size()) + " coordinates, expected " + std::to_string(dim)));
  for (size_t d = 0; d < j.size(); ++d) {
    if (!j[d].isNumber() || !std::isfinite(j[d].asNumber()))
      return Status::fail(at(path, place + "[" + std::to_string(d) + "]", "expected a finite number"));
    out.push_back(j[d].asNumber());
  }
  return Status::ok();
}

}  // namespace

Result<GridFitInput> parseGridJson(std::string_view text, const std::string& path) {
  using R = Result<GridFitInput>;
  auto json = topLevel(text, path);
  if (!json) return R::failFrom(json);
  const Json* ju = json->find("u");
  const Json* jv = json->find("v");
  const Json* jz = json->find("values");
  if (!ju || !jv || !jz) return R::fail(at(path, "top level", "needs the keys \"u\", \"v\" and \"values\""));
  GridFitInput in;
  auto u = numberArray(*ju, path, "key \"u\"");
  if (!u) return R::failFrom(u);
  auto v = numberArray(*jv, path, "key \"v\"");
  if (!v) return R::failFrom(v);
  in.u = std::move(*u);
  in.v = std::move(*v);
  if (!jz->isArray() || jz->size() != in.u.size())
    return R::fail(at(path, "key \"values\"", "expected " + std::to_string(in.u.size()) + " rows (one per u)"));
  for (size_t i = 0; i < jz->size(); ++i) {
    const Json& row = (*jz)[i];
    const std::string place = "key \"values\"[" + std::to_string(i) + "]";
    if (!row.isArray() || row.size() != in.v.size())
      return R::fail(at(path, place, "expected " + std::to_string(in.v.size()) + " values (one per v)"));
    for (size_t j = 0; j < row.size(); ++j)
      if (Status st = appendValue(row[j], path, place + "[" + std::to_string(j) + "]", in.dim, in.values); !st)
        return R::failFrom(st);
  }
  // parsur's periodic options.
  for (auto [key, target] : {std::pair<const char*, bool*>{"periodic_u", &in.periodicU}, {"periodic_v", &in.periodicV}}) {
    const Json* flag = json->find(key);
    if (!flag) continue;
    if (!flag->isBool()) return R::fail(at(path, std::string("key \"") + key + "\"", "expected true or false"));
    *target = flag->asBool();
  }
  return in;
}

Result<CurveFitInput> parsePointsJson(std::string_view text, const std::string& path) {
  using R = Result<CurveFitInput>;
  auto json = topLevel(text, path);
  if (!json) return R::failFrom(json);
  const Json* jp = json->find("points");
  if (!jp || !jp->isArray()) return R::fail(at(path, "key \"points\"", "missing or not an array"));
  CurveFitInput in;
  for (size_t i = 0; i < jp->size(); ++i)
    if (Status st = appendValue((*jp)[i], path, "key \"points\"[" + std::to_string(i) + "]", in.dim, in.values); !st)
      return R::failFrom(st);
  in.points = jp->size();
  if (const Json* jt = json->find("t")) {
    auto tv = numberArray(*jt, path, "key \"t\"");
    if (!tv) return R::failFrom(tv);
    if (tv->size() != in.points)
      return R::fail(at(path, "key \"t\"", "has " + std::to_string(tv->size()) + " numbers for " +
                                               std::to_string(in.points) + " points"));
    in.t = std::move(*tv);
  } else if (in.points == 0) {
    return R::fail(at(path, "key \"points\"", "is empty"));
  }
  return in;
}

}  // namespace bf
