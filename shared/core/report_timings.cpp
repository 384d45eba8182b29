// Timings split from reports (see report_timings.h).
#include "core/report_timings.h"

namespace bf {

bool isTimingKey(std::string_view key) {
  return key == "seconds" || (key.size() > 2 && key.substr(key.size() - 2) == "_s");
}

Json withoutTimings(const Json& report) {
  if (report.isArray()) {
    Json out = Json::array();
    for (const Json& item : report.asArray()) out.push(withoutTimings(item));
    return out;
  }
  if (!report.isObject()) return report;
  Json out = Json::object();
  for (const auto& [key, value] : report.asObject())
    if (!isTimingKey(key)) out.set(key, withoutTimings(value));
  return out;
}

Json timingsOf(const Json& report) {
  if (report.isArray()) {
    Json out = Json::array();
    bool any = false;
    for (const Json& item : report.asArray()) {
      Json t = timingsOf(item);
      any |= !t.isNull();
      out.push(std::move(t));
    }
    return any ? out : Json();
  }
  if (!report.isObject()) return Json();
  Json out = Json::object();
  for (const auto& [key, value] : report.asObject()) {
    if (isTimingKey(key))
      out.set(key, value);
    else if (Json t = timingsOf(value); !t.isNull())
      out.set(key, std::move(t));
  }
  return out.size() ? out : Json();
}

}  // namespace bf
