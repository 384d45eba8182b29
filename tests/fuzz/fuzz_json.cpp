// libFuzzer target: core/json.h on arbitrary text (see CMakeLists.txt): parseJson, and validateJson, which
// must accept exactly what parseJson accepts with the same message; then JsonCursor walks the text (valid or
// not: it must end and stay in bounds).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "core/json.h"
#include "core/json_cursor.h"

namespace {
void walk(bf::JsonCursor& c, int depth) {
  const bf::Json::Type t = c.peekType();
  if (depth > 600 || (t != bf::Json::Type::Array && t != bf::Json::Type::Object)) {
    double d = 0;
    if (t != bf::Json::Type::Number || !c.readNumber(d)) c.skipValue();
    return;
  }
  c.enter();
  std::string key;
  if (t == bf::Json::Type::Array) {
    while (c.next()) walk(c, depth + 1);
  } else {
    while (c.nextMember(key)) walk(c, depth + 1);
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto parsed = bf::parseJson(text);
  const bf::Status valid = bf::validateJson(text);
  if (valid.isOk() != parsed.isOk() || (!valid && valid.message() != parsed.message())) std::abort();
  bf::JsonCursor cursor(text);
  walk(cursor, 0);
  return 0;
}
