// SWC reading and writing (shared/neurons/swc.h; docs/formats.md "SWC cells and drawer trees").
//
// Two passes: the first reads every row (columns, numbers, ranges, duplicate ids), the second checks the
// parents.  A parent that is not yet defined on its child's line is told apart as a cycle (following
// parents from it leads back to the child), a child before its parent (it is defined later) or a
// missing parent (never defined): three different mistakes of a tracing or conversion tool.
#include "neurons/swc.h"

#include "core/double_text.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <unordered_map>

namespace bf {
namespace {

// A point count no real reconstruction approaches (the largest NeuroMorpho cells have ~1e6 points); with it
// a point's index fits an int.
constexpr size_t kMaxPoints = 100000000;

struct Row {
  long long id = 0, parent = -1;
  int type = 0, line = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double radius = 0;
};

// Ids -> rows.  While the ids rise strictly (the usual file: no duplicate possible), a binary search in
// them; a hash map from the first id that does not (a million-cell drawer file parses twice as fast).
class IdIndex {
 public:
  // -1 when `id` is new (it gets the next row), else the row that already has it.
  int insert(long long id) {
    const int row = static_cast<int>(ids_.size());
    if (sorted_ && (ids_.empty() || id > ids_.back())) {
      ids_.push_back(id);
      return -1;
    }
    if (sorted_) {
      sorted_ = false;
      map_.reserve(ids_.size() * 2 + 16);
      for (size_t i = 0; i < ids_.size(); ++i) map_.emplace(ids_[i], static_cast<int>(i));
    }
    const auto [it, inserted] = map_.emplace(id, row);
    if (!inserted) return it->second;
    ids_.push_back(id);
    return -1;
  }
  // The row of `id`, -1 when none.
  int find(long long id) const {
    if (sorted_) {
      const auto it = std::lower_bound(ids_.begin(), ids_.end(), id);
      return it != ids_.end() && *it == id ? static_cast<int>(it - ids_.begin()) : -1;
    }
    const auto it = map_.find(id);
    return it == map_.end() ? -1 : it->second;
  }

 private:
  std::vector<long long> ids_;
  bool sorted_ = true;
  std::unordered_map<long long, int> map_;
};

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

bool parseInteger(std::string_view s, long long& out) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

void appendInteger(std::string& out, long long v) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

Result<SwcFile> parse(std::string_view text, const std::string& path, bool singleCell) {
  auto fail = [&](int line, const std::string& problem) {
    return Result<SwcFile>::fail(path + ": line " + std::to_string(line) + ": " + problem);
  };
  SwcFile file;
  std::vector<Row> rows;
  IdIndex rowOf;  // id -> index into rows
  int line = 0;
  size_t start = 0;
  static const char* kColumns[] = {"id", "type", "x", "y", "z", "radius", "parent"};
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view l = text.substr(start, end - start);
    start = end + 1;
    ++line;
    size_t first = 0;
    while (first < l.size() && isSpace(l[first])) ++first;
    if (first == l.size()) continue;
    if (l[first] == '#') {
      std::string_view c = l.substr(first + 1);
      while (!c.empty() && c.back() == '\r') c.remove_suffix(1);  // CRLF; and so no comment ends in CR
      file.comments.emplace_back(c);
      continue;
    }
    if (const size_t hash = l.find('#'); hash != std::string_view::npos)
      l = l.substr(0, hash);  // trailing comment
    std::string_view tokens[8];
    int count = 0;
    for (size_t i = first; i < l.size();) {
      while (i < l.size() && isSpace(l[i])) ++i;
      if (i == l.size()) break;
      size_t j = i;
      while (j < l.size() && !isSpace(l[j])) ++j;
      if (count < 8) tokens[count] = l.substr(i, j - i);
      ++count;
      i = j;
    }
    if (count != 7)
      return fail(line, "expected 7 columns (id type x y z radius parent), found " + std::to_string(count));
    if (rows.size() >= kMaxPoints) return fail(line, "more than " + std::to_string(kMaxPoints) + " points");
    Row r;
    r.line = line;
    long long type = 0;
    if (!parseInteger(tokens[0], r.id))
      return fail(line, "id: expected an integer, got '" + std::string(tokens[0]) + "'");
    if (r.id < 1 || r.id > kSwcMaxId)
      return fail(line, "id " + std::string(tokens[0]) + " out of range 1.." + std::to_string(kSwcMaxId));
    if (!parseInteger(tokens[1], type))
      return fail(line, "type: expected an integer, got '" + std::string(tokens[1]) + "'");
    if (type < 0 || type > kSwcMaxType)
      return fail(line, "unknown type code " + std::string(tokens[1]) +
                            " (0 undefined, 1 soma, 2 axon, 3 basal, 4 apical, 5.." +
                            std::to_string(kSwcMaxType) + " custom)");
    r.type = static_cast<int>(type);
    for (int c = 0; c < 4; ++c) {
      double v = 0;
      if (!parseDouble(tokens[2 + c], v))
        return fail(line, std::string(kColumns[2 + c]) + ": expected a number, got '" +
                              std::string(tokens[2 + c]) + "'");
      if (!std::isfinite(v))
        return fail(line, std::string(kColumns[2 + c]) + ": non-finite number " + std::string(tokens[2 + c]));
      if (std::abs(v) > kSwcMaxCoordinate)
        return fail(line, std::string(kColumns[2 + c]) + ": " + std::string(tokens[2 + c]) +
                              " out of range (|value| <= 1e9)");
      if (c < 3)
        r.position[c] = v;
      else
        r.radius = v;
    }
    if (r.radius < 0) return fail(line, "negative radius " + std::string(tokens[5]));
    if (!parseInteger(tokens[6], r.parent))
      return fail(line, "parent: expected an integer, got '" + std::string(tokens[6]) + "'");
    if (r.parent != -1 && (r.parent < 1 || r.parent > kSwcMaxId))
      return fail(line, "parent " + std::string(tokens[6]) + ": expected -1 (a root) or an id 1.." +
                            std::to_string(kSwcMaxId));
    if (const int earlier = rowOf.insert(r.id); earlier >= 0)
      return fail(line, "duplicate id " + std::to_string(r.id) + " (first on line " +
                            std::to_string(rows[earlier].line) + ")");
    rows.push_back(r);
  }
  if (rows.empty()) return fail(line == 0 ? 1 : line, "empty file: no points");

  // Parents, in file order: each defined on an earlier line.
  std::vector<int> cellOf(rows.size(), -1), indexInCell(rows.size(), -1);
  int firstRootLine = 0;
  for (size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    int parentRow = -1;
    if (r.parent == -1) {
      if (singleCell && firstRootLine)
        return fail(r.line, "a second root (parent -1; the first is on line " +
                                std::to_string(firstRootLine) + "): a template cell has exactly one root");
      if (!firstRootLine) firstRootLine = r.line;
      cellOf[i] = static_cast<int>(file.cells.size());
      file.cells.emplace_back();
    } else {
      const int p = rowOf.find(r.parent);
      if (p < 0) return fail(r.line, "missing parent: no point has id " + std::to_string(r.parent));
      if (p >= static_cast<int>(i)) {
        // Follow the parents from p (each step to an existing row): back to i is a cycle.
        int q = p;
        for (size_t steps = 0; steps <= rows.size(); ++steps) {
          if (q == static_cast<int>(i))
            return fail(r.line, "cycle: point " + std::to_string(r.id) +
                                    " is its own ancestor (through parent " + std::to_string(r.parent) + ")");
          if (rows[q].parent == -1) break;
          const int next = rowOf.find(rows[q].parent);
          if (next < 0) break;
          q = next;
        }
        return fail(r.line, "child before its parent: parent " + std::to_string(r.parent) +
                                " is defined later, on line " + std::to_string(rows[p].line));
      }
      cellOf[i] = cellOf[p];
      parentRow = p;
    }
    SwcCell& cell = file.cells[cellOf[i]];
    SwcPoint point;
    point.id = r.id;
    point.type = r.type;
    point.position = r.position;
    point.radius = r.radius;
    point.parent = parentRow < 0 ? -1 : indexInCell[parentRow];
    indexInCell[i] = static_cast<int>(cell.points.size());
    cell.points.push_back(point);
  }
  return file;
}

}  // namespace

Result<SwcFile> parseSwc(std::string_view text, const std::string& path) { return parse(text, path, false); }
Result<SwcFile> parseSwcCell(std::string_view text, const std::string& path) {
  return parse(text, path, true);
}

namespace {

void appendPoint(std::string& out, long long id, const SwcPoint& p, long long parentId) {
  appendInteger(out, id);
  out += ' ';
  appendInteger(out, p.type);
  for (int c = 0; c < 3; ++c) {
    out += ' ';
    appendDouble(out, p.position[c]);
  }
  out += ' ';
  appendDouble(out, p.radius);
  out += ' ';
  appendInteger(out, parentId);
  out += '\n';
}

}  // namespace

std::string writeSwc(const SwcFile& file) {
  std::string out;
  size_t points = 0;
  for (const SwcCell& c : file.cells) points += c.points.size();
  out.reserve(points * 64);
  for (const std::string& c : file.comments) {
    out += '#';
    out += c;
    out += '\n';
  }
  for (const SwcCell& cell : file.cells)
    for (const SwcPoint& p : cell.points)
      appendPoint(out, p.id, p, p.parent < 0 ? -1 : cell.points[p.parent].id);
  return out;
}

void appendSwcCell(std::string& out, const SwcCell& cell, long long firstId) {
  for (size_t i = 0; i < cell.points.size(); ++i) {
    const SwcPoint& p = cell.points[i];
    appendPoint(out, firstId + static_cast<long long>(i), p, p.parent < 0 ? -1 : firstId + p.parent);
  }
}

double cableLength(const SwcCell& cell) {
  double length = 0;
  for (const SwcPoint& p : cell.points)
    if (p.parent >= 0) length += (p.position - cell.points[p.parent].position).norm();
  return length;
}

}  // namespace bf
