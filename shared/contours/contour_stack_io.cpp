// Contour stack format v1: reader with full validation, writer, summary.
// The format and every error message are documented in docs/formats.md
// ("Contour stack (brainforest-contours v1)").  The reader builds no document
// tree of the file: validateJson checks the syntax, then a JsonCursor reads the
// points straight into the stack (a stack of hundreds of MB needs about its
// size in memory, not ten times it).
#include "contours/contour_stack_io.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

#include "contours/contour_nesting.h"
#include "contours/polygon_geometry.h"
#include "core/json_cursor.h"

namespace bf {
namespace {

constexpr const char* kFormatName = "brainforest-contours";
constexpr int kFormatVersion = 1;
// Frames are written with ~17 significant digits; anything off by more than
// this is a frame the writer did not intend to be orthonormal.
constexpr double kFrameTolerance = 1e-6;

std::string num(double d) { return formatNumber(d); }
std::string quoted(const std::string& s) { return "\"" + s + "\""; }

const char* typeName(Json::Type type) {
  switch (type) {
    case Json::Type::Null: return "null";
    case Json::Type::Bool: return "a boolean";
    case Json::Type::Number: return "a number";
    case Json::Type::String: return "a string";
    case Json::Type::Array: return "an array";
    case Json::Type::Object: return "an object";
  }
  return "a value";
}
const char* typeName(const Json& j) { return typeName(j.type()); }

// A small value of the top level (format, version, ...) or a link, as a tree.  An array or object of more
// than kSmallValue bytes is not parsed (it could be most of the file): an empty one stands for it, which
// fails the same checks with the same message (a link is 3 numbers, format/version/units/name are scalars).
constexpr size_t kSmallValue = 64 * 1024;
Json smallValue(std::string_view span) {
  if (span.size() > kSmallValue && (span.front() == '[' || span.front() == '{'))
    return span.front() == '[' ? Json::array() : Json::object();
  auto parsed = parseJson(span);
  return parsed ? std::move(*parsed) : Json();
}

Result<Eigen::Vector3d> readVector3(const Json& frame, const char* key) {
  const Json* j = frame.find(key);
  const std::string where = std::string("frame.") + key;
  if (!j) return Result<Eigen::Vector3d>::fail("frame: missing key \"" + std::string(key) + "\"");
  if (!j->isArray() || j->size() != 3 || !(*j)[0].isNumber() || !(*j)[1].isNumber() || !(*j)[2].isNumber())
    return Result<Eigen::Vector3d>::fail(where + ": expected an array of 3 numbers");
  Eigen::Vector3d v((*j)[0].asNumber(), (*j)[1].asNumber(), (*j)[2].asNumber());
  if (!v.allFinite()) return Result<Eigen::Vector3d>::fail(where + ": non-finite number");
  return v;
}

Result<SectionFrame> readFrame(const Json& root) {
  const Json* j = root.find("frame");
  if (!j) return Result<SectionFrame>::fail("missing key \"frame\"");
  if (!j->isObject()) return Result<SectionFrame>::fail(std::string("\"frame\" is ") + typeName(*j) + ", not an object");
  SectionFrame f;
  auto origin = readVector3(*j, "origin");
  if (!origin) return Result<SectionFrame>::failFrom(origin);
  auto u = readVector3(*j, "u");
  if (!u) return Result<SectionFrame>::failFrom(u);
  auto v = readVector3(*j, "v");
  if (!v) return Result<SectionFrame>::failFrom(v);
  auto n = readVector3(*j, "normal");
  if (!n) return Result<SectionFrame>::failFrom(n);
  f.origin = *origin, f.uAxis = *u, f.vAxis = *v, f.normal = *n;
  const std::pair<const char*, double> norms[] = {{"|u|", u->norm()}, {"|v|", v->norm()}, {"|normal|", n->norm()}};
  for (const auto& [name, value] : norms)
    if (std::abs(value - 1.0) > kFrameTolerance)
      return Result<SectionFrame>::fail("frame: not orthonormal (" + std::string(name) + " = " + num(value) + ")");
  const std::pair<const char*, double> dots[] = {
      {"u.v", u->dot(*v)}, {"u.normal", u->dot(*n)}, {"v.normal", v->dot(*n)}};
  for (const auto& [name, value] : dots)
    if (std::abs(value) > kFrameTolerance)
      return Result<SectionFrame>::fail("frame: not orthonormal (" + std::string(name) + " = " + num(value) + ")");
  if (u->cross(*v).dot(*n) < 0)
    return Result<SectionFrame>::fail("frame: left-handed (u x v = -normal; expected u x v = normal)");
  return f;
}

// One contour as written, with repeated consecutive points (and a repeated
// closing point) removed.  `original[i]` is the index in the file of point i,
// so that messages name the points the author wrote.
struct ReadContour {
  Contour points;
  std::vector<int> original;
};

// The contour at the cursor, its points converted where they lie in the text.
Result<ReadContour> readContour(JsonCursor& cursor, const std::string& where) {
  const Json::Type type = cursor.peekType();
  if (type != Json::Type::Array)
    return Result<ReadContour>::fail(where + ": " + typeName(type) + ", not an array of points");
  ReadContour c;
  cursor.enter();
  for (size_t i = 0; cursor.next(); ++i) {
    const auto bad = [&](const char* what) {
      return Result<ReadContour>::fail(where + ", point " + std::to_string(i) + ": " + what);
    };
    if (cursor.peekType() != Json::Type::Array) return bad("expected [u, v] numbers");
    double uv[2];
    size_t n = 0;
    cursor.enter();
    while (cursor.next()) {
      if (n == 2 || cursor.peekType() != Json::Type::Number || !cursor.readNumber(uv[n])) return bad("expected [u, v] numbers");
      ++n;
    }
    if (n != 2) return bad("expected [u, v] numbers");
    const Eigen::Vector2d q(uv[0], uv[1]);
    if (!q.allFinite()) return bad("non-finite coordinate");
    if (!c.points.empty() && c.points.back() == q) continue;
    c.points.push_back(q);
    c.original.push_back(static_cast<int>(i));
  }
  while (c.points.size() > 1 && c.points.back() == c.points.front()) {
    c.points.pop_back();
    c.original.pop_back();
  }
  std::vector<std::pair<double, double>> distinct;
  distinct.reserve(c.points.size());
  for (const auto& p : c.points) distinct.emplace_back(p.x(), p.y());
  std::sort(distinct.begin(), distinct.end());
  const size_t count = std::unique(distinct.begin(), distinct.end()) - distinct.begin();
  if (count < 3)
    return Result<ReadContour>::fail(where + ": fewer than 3 distinct points (" + std::to_string(count) + ")");
  return c;
}

Status checkSectionGeometry(const std::vector<ReadContour>& read, const std::vector<Contour>& contours, size_t k) {
  ConflictSearchOptions search;
  // Report the first conflict in (contour, edge) order among the first few
  // found, so messages do not depend on the grid's cell order.
  search.maxConflicts = 1024;
  auto conflicts = findEdgeConflicts(contours, search);
  if (conflicts.empty()) return Status::ok();
  const EdgeConflict& c = *std::min_element(conflicts.begin(), conflicts.end(), [](const EdgeConflict& x, const EdgeConflict& y) {
    return std::tie(x.contourA, x.edgeA, x.contourB, x.edgeB) < std::tie(y.contourA, y.edgeA, y.contourB, y.edgeB);
  });
  const std::string section = "section " + std::to_string(k);
  const int ea = read[c.contourA].original[c.edgeA], eb = read[c.contourB].original[c.edgeB];
  if (c.contourA == c.contourB)
    return Status::fail(section + ", contour " + std::to_string(c.contourA) + ": self-intersecting contour (edges " +
                        std::to_string(ea) + " and " + std::to_string(eb) + (c.crossing ? " cross)" : " touch)"));
  const std::string verb = c.crossing ? "cross" : "touch";
  return Status::fail(section + ", contour " + std::to_string(c.contourA) + ": " +
                      (c.crossing ? "crosses" : "touches") + " contour " + std::to_string(c.contourB) + " (edge " +
                      std::to_string(ea) + " and edge " + std::to_string(eb) + " of contour " +
                      std::to_string(c.contourB) + " " + verb + ")");
}

Result<std::vector<ContourLink>> readLinks(std::string_view span, const std::vector<Section>& sections) {
  std::vector<ContourLink> links;
  JsonCursor cursor(span);
  if (cursor.peekType() != Json::Type::Array)
    return Result<std::vector<ContourLink>>::fail(std::string("\"links\" is ") + typeName(cursor.peekType()) + ", not an array");
  cursor.enter();
  for (size_t i = 0; cursor.next(); ++i) {
    const Json l = smallValue(cursor.skipValue());
    const std::string where = "links[" + std::to_string(i) + "]";
    bool ok = l.isArray() && l.size() == 3;
    for (size_t e = 0; ok && e < 3; ++e)
      ok = l[e].isNumber() && std::floor(l[e].asNumber()) == l[e].asNumber() && l[e].asNumber() >= 0 &&
           l[e].asNumber() < 2147483647.0;
    if (!ok) return Result<std::vector<ContourLink>>::fail(where + ": expected [section, from, to] with non-negative integers");
    ContourLink link{static_cast<int>(l[0].asNumber()), static_cast<int>(l[1].asNumber()),
                     static_cast<int>(l[2].asNumber())};
    if (static_cast<size_t>(link.section) + 1 >= sections.size())
      return Result<std::vector<ContourLink>>::fail(where + ": section " + std::to_string(link.section) +
                                                    " has no next section to link to");
    if (static_cast<size_t>(link.from) >= sections[link.section].contours.size())
      return Result<std::vector<ContourLink>>::fail(where + ": section " + std::to_string(link.section) +
                                                    " has no contour " + std::to_string(link.from));
    if (static_cast<size_t>(link.to) >= sections[link.section + 1].contours.size())
      return Result<std::vector<ContourLink>>::fail(where + ": section " + std::to_string(link.section + 1) +
                                                    " has no contour " + std::to_string(link.to));
    links.push_back(link);
  }
  return links;
}

}  // namespace

Result<ContourStack> parseContourStack(std::string_view text) {
  using R = Result<ContourStack>;
  // Syntax first, as a whole (the same messages as parseJson), then one pass over the text that converts the
  // points where they lie: no document tree of the file is built (docs/formats.md, "Big files").
  if (Status s = validateJson(text); !s) return R::fail("not JSON: " + s.message());
  JsonCursor top(text);
  if (top.peekType() != Json::Type::Object)
    return R::fail(std::string("not a contour stack: the top level is ") + typeName(top.peekType()) + ", not an object");
  // The top level's members; a repeated key's last value counts, as in parseJson.
  Json root = Json::object();
  std::string_view sectionsSpan, linksSpan;
  bool hasSections = false, hasLinks = false;
  std::string key;
  top.enter();
  while (top.nextMember(key)) {
    const std::string_view value = top.skipValue();
    if (key == "sections") {
      sectionsSpan = value, hasSections = true;
    } else if (key == "links") {
      linksSpan = value, hasLinks = true;
    } else if (key == "format" || key == "version" || key == "units" || key == "name") {
      root.set(key, smallValue(value));
    } else if (key == "frame") {
      auto frame = parseJson(value);
      root.set(key, frame ? std::move(*frame) : Json());
    }
  }
  const Json* format = root.find("format");
  if (!format) return R::fail("missing key \"format\"");
  if (!format->isString() || format->asString() != kFormatName)
    return R::fail("format is " + (format->isString() ? quoted(format->asString()) : std::string(typeName(*format))) +
                   ", expected \"" + kFormatName + "\"");
  const Json* version = root.find("version");
  if (!version) return R::fail("missing key \"version\"");
  if (!version->isNumber() || version->asNumber() != kFormatVersion)
    return R::fail("unsupported version " + (version->isNumber() ? num(version->asNumber()) : std::string(typeName(*version))) +
                   " (this reader knows version 1)");
  const Json* units = root.find("units");
  if (!units) return R::fail("missing key \"units\"");
  if (!units->isString() || units->asString() != "mm")
    return R::fail("units " + (units->isString() ? quoted(units->asString()) : std::string(typeName(*units))) +
                   " not supported (expected \"mm\")");

  ContourStack stack;
  if (const Json* name = root.find("name")) {
    if (!name->isString()) return R::fail(std::string("\"name\" is ") + typeName(*name) + ", not a string");
    stack.name = name->asString();
  }
  auto frame = readFrame(root);
  if (!frame) return R::failFrom(frame);
  stack.frame = *frame;

  if (!hasSections) return R::fail("missing key \"sections\"");
  JsonCursor cursor(sectionsSpan);
  if (cursor.peekType() != Json::Type::Array)
    return R::fail(std::string("\"sections\" is ") + typeName(cursor.peekType()) + ", not an array");
  cursor.enter();
  for (size_t k = 0; cursor.next(); ++k) {
    const std::string where = "section " + std::to_string(k);
    if (cursor.peekType() != Json::Type::Object) return R::fail(where + ": " + typeName(cursor.peekType()) + ", not an object");
    // Offset before contours whatever their order in the file: find both, then read.
    std::string_view offsetSpan, contoursSpan;
    bool hasOffset = false, hasContours = false;
    cursor.enter();
    while (cursor.nextMember(key)) {
      const std::string_view value = cursor.skipValue();
      if (key == "offset") offsetSpan = value, hasOffset = true;
      if (key == "contours") contoursSpan = value, hasContours = true;
    }
    if (!hasOffset) return R::fail(where + ": missing key \"offset\"");
    JsonCursor offset(offsetSpan);
    Section section;
    if (offset.peekType() != Json::Type::Number || !offset.readNumber(section.offset))
      return R::fail(where + ": \"offset\" is " + typeName(offset.peekType()) + ", not a number");
    if (!std::isfinite(section.offset)) return R::fail(where + ": non-finite offset");
    if (k > 0 && !(section.offset > stack.sections.back().offset))
      return R::fail(where + ": offset " + num(section.offset) + " does not increase (section " + std::to_string(k - 1) +
                     " has offset " + num(stack.sections.back().offset) + ")");
    if (!hasContours) return R::fail(where + ": missing key \"contours\"");
    JsonCursor contours(contoursSpan);
    if (contours.peekType() != Json::Type::Array)
      return R::fail(where + ": \"contours\" is " + typeName(contours.peekType()) + ", not an array");
    std::vector<ReadContour> read;
    contours.enter();
    for (size_t i = 0; contours.next(); ++i) {
      auto c = readContour(contours, where + ", contour " + std::to_string(i));
      if (!c) return R::failFrom(c);
      read.push_back(std::move(*c));
    }
    section.contours.reserve(read.size());
    for (const auto& c : read) section.contours.push_back(c.points);  // a copy of exactly the points' size
    if (Status s = checkSectionGeometry(read, section.contours, k); !s) return R::failFrom(s);
    normalizeSection(section);
    stack.sections.push_back(std::move(section));
  }
  if (hasLinks) {
    auto links = readLinks(linksSpan, stack.sections);
    if (!links) return R::failFrom(links);
    stack.links = std::move(*links);
  }
  return stack;
}

std::string writeContourStack(const ContourStack& stack) {
  auto vec3 = [](const Eigen::Vector3d& v) { return Json::numbers(v.data(), v.data() + 3); };
  Json frame = Json::object();
  frame.set("origin", vec3(stack.frame.origin))
      .set("u", vec3(stack.frame.uAxis))
      .set("v", vec3(stack.frame.vAxis))
      .set("normal", vec3(stack.frame.normal));
  Json sections = Json::array();
  for (const Section& s : stack.sections) {
    Json contours = Json::array();
    for (const Contour& c : s.contours) {
      Json points = Json::array();
      points.asArray().reserve(c.size());
      for (const auto& p : c) points.push(Json::numbers(p.data(), p.data() + 2));
      contours.push(std::move(points));
    }
    Json section = Json::object();
    section.set("offset", s.offset).set("contours", std::move(contours));
    sections.push(std::move(section));
  }
  Json root = Json::object();
  root.set("format", kFormatName)
      .set("version", kFormatVersion)
      .set("units", "mm")
      .set("name", stack.name)
      .set("frame", std::move(frame))
      .set("sections", std::move(sections));
  if (!stack.links.empty()) {
    Json links = Json::array();
    for (const auto& l : stack.links) links.push(Json(Json::Array{Json(l.section), Json(l.from), Json(l.to)}));
    root.set("links", std::move(links));
  }
  return root.dump(1) + "\n";
}

Json summarizeContourStack(const ContourStack& stack) {
  size_t contours = 0, points = 0;
  int maxDepth = 0;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Section& s : stack.sections) {
    contours += s.contours.size();
    for (size_t i = 0; i < s.contours.size(); ++i) {
      points += s.contours[i].size();
      if (i < s.depth.size()) maxDepth = std::max(maxDepth, s.depth[i]);
      for (const auto& p : s.contours[i]) {
        Eigen::Vector3d w = stack.toWorld(s.offset, p);
        lo = lo.cwiseMin(w);
        hi = hi.cwiseMax(w);
      }
    }
  }
  Json summary = Json::object();
  summary.set("kind", "contours")
      .set("name", stack.name)
      .set("sections", stack.sections.size())
      .set("contours", contours)
      .set("points", points);
  if (points > 0)
    summary.set("bbox", Json(Json::Array{Json::numbers(lo.data(), lo.data() + 3), Json::numbers(hi.data(), hi.data() + 3)}));
  else
    summary.set("bbox", Json());
  summary.set("max_nesting_depth", maxDepth).set("links", stack.links.size());
  return summary;
}

}  // namespace bf
