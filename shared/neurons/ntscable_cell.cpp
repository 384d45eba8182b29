// ntscable's NEURON form read without NEURON (neurons/ntscable_cell.h): the program part (before the data) is
// only checked for ntscable's statements and read for the sections' names, counts and the soma's connections;
// the data part is read as the geometry() procedure's fscan() calls would, in the same order.  The SWC
// follows tools/nrn_to_swc.py step for step (NEURON's float 3-D points, arc-length nearest connection points,
// the soma's two chains, NEURON's child order: a section's children latest connected first).
#include "neurons/ntscable_cell.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <vector>

#include "core/double_text.h"

namespace bf {
namespace {

constexpr const char* kSomaMarker = "SOMA COORDINATES AND DIAMETERS:";
constexpr const char* kNeuriteMarker = "NEURITE COORDINATES AND DIAMETERS:";
constexpr const char* kConnectionMarker = "CONNECTIONS:";
constexpr double kMaxPoints = 10000000;  // bounds what a file can make us allocate

std::string trim(std::string_view s) {
  size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return std::string(s.substr(a, b - a));
}

std::string withoutSpaces(std::string_view s) {
  std::string out;
  for (char c : s)
    if (!std::isspace(static_cast<unsigned char>(c))) out += c;
  return out;
}

// The hoc program without its /* */ and // comments.
std::string stripComments(std::string_view code) {
  std::string out;
  for (size_t i = 0; i < code.size(); ++i) {
    if (code.compare(i, 2, "/*") == 0) {
      const size_t end = code.find("*/", i + 2);
      if (end == std::string_view::npos) break;
      i = end + 1;
    } else if (code.compare(i, 2, "//") == 0) {
      while (i < code.size() && code[i] != '\n') ++i;
      out += '\n';
    } else {
      out += code[i];
    }
  }
  return out;
}

struct Section {
  std::string name;
  std::string tree;  // the tree's name ("dendrite_1"); empty for the soma
  std::vector<Eigen::Vector3d> points;
  std::vector<double> radii;
  int parent = -1;
  double x = 0;               // connection location on the parent, 0..1
  std::vector<int> children;  // in connection order
};

// The 3-D point of `s` nearest in arc length to x * L (the first of two equally near).
size_t nearestPoint(const Section& s, double x) {
  std::vector<double> arc(1, 0.0);
  for (size_t i = 1; i < s.points.size(); ++i)
    arc.push_back(arc.back() + (s.points[i] - s.points[i - 1]).norm());
  const double target = x * arc.back();
  size_t best = 0;
  for (size_t i = 1; i < arc.size(); ++i)
    if (std::abs(arc[i] - target) < std::abs(arc[best] - target)) best = i;
  return best;
}

int sectionType(const std::string& name, const std::string& tree, const std::string& apicalTree) {
  std::string base = name.substr(0, name.find('['));
  if (const size_t dot = base.rfind('.'); dot != std::string::npos) base = base.substr(dot + 1);
  std::transform(base.begin(), base.end(), base.begin(), [](unsigned char c) { return std::tolower(c); });
  if (base == "soma") return kSwcSoma;
  if (base.rfind("axon", 0) == 0) return kSwcAxon;
  if (base.rfind("apic", 0) == 0 || (!apicalTree.empty() && tree == apicalTree)) return kSwcApical;
  return kSwcBasal;
}

// The numbers of a data part, in order.
class Numbers {
 public:
  Numbers(std::string_view text, std::string where) : where_(std::move(where)) {
    size_t i = 0;
    while (i < text.size()) {
      while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
      const size_t start = i;
      while (i < text.size() && !std::isspace(static_cast<unsigned char>(text[i]))) ++i;
      if (i > start) tokens_.push_back(text.substr(start, i - start));
    }
  }
  Status next(double& out) {
    if (at_ >= tokens_.size()) return Status::fail(where_ + ": a number is missing at its end");
    const std::string_view t = tokens_[at_++];
    if (!parseDouble(t, out) || !std::isfinite(out))
      return Status::fail(where_ + ": expected a number, got '" + std::string(t) + "'");
    return Status::ok();
  }
  Status count(long long& out, long long lo, long long hi) {
    double d = 0;
    if (auto s = next(d); !s) return s;
    if (d != std::floor(d) || d < static_cast<double>(lo) || d > static_cast<double>(hi))
      return Status::fail(where_ + ": expected an integer in " + std::to_string(lo) + ".." +
                          std::to_string(hi) + ", got " + std::string(tokens_[at_ - 1]));
    out = static_cast<long long>(d);
    return Status::ok();
  }
  bool done() const { return at_ == tokens_.size(); }
  const std::string& where() const { return where_; }

 private:
  std::vector<std::string_view> tokens_;
  size_t at_ = 0;
  std::string where_;
};

// d rounded to the nearest float, as NEURON stores a 3-D point.  Through a volatile: with plain casts in
// readPoints, Debian's GCC 12 at -O2 and -O3 kept the double (the pyramid's soma had 9.1 where NEURON has
// 9.1000003814697266; -O1 rounded), as tests/native/test_ntscable_cell.cpp showed.
double singlePrecision(double d) {
  volatile float f = static_cast<float>(d);
  return static_cast<double>(f);
}

// pt3dadd(x, y, z, abs(d)): NEURON keeps 3-D points in single precision.
Status readPoints(Numbers& numbers, long long n, Section& s) {
  for (long long k = 0; k < n; ++k) {
    double v[4];
    for (double& c : v)
      if (auto st = numbers.next(c); !st) return st;
    s.points.emplace_back(singlePrecision(v[0]), singlePrecision(v[1]), singlePrecision(v[2]));
    s.radii.push_back(singlePrecision(std::abs(v[3])) / 2);
  }
  return Status::ok();
}

}  // namespace

Result<SwcFile> parseNtscableCell(std::string_view text, const std::string& path,
                                  const std::string& apicalTree) {
  using R = Result<SwcFile>;
  const size_t somaAt = text.find(kSomaMarker);
  const size_t neuriteAt = text.find(kNeuriteMarker);
  const size_t connectionAt = text.find(kConnectionMarker);
  if (somaAt == std::string_view::npos || neuriteAt == std::string_view::npos ||
      connectionAt == std::string_view::npos || !(somaAt < neuriteAt && neuriteAt < connectionAt))
    return R::fail(path + ": not ntscable's NEURON form (expected its data parts \"" + kSomaMarker +
                   "\", \"" + kNeuriteMarker + "\", \"" + kConnectionMarker + "\")");
  const std::string code = stripComments(text.substr(0, somaAt));
  if (withoutSpaces(code).find("pt3dadd($1,$2,$3,abs($4))") == std::string::npos)
    return R::fail(path +
                   ": not ntscable's NEURON form (no pt3dadd($1,$2,$3,abs($4)) in its chkspine procedure)");

  // create soma, T1[N1], ...: a statement continued by backslashes.
  size_t at = code.find("create");
  while (at != std::string::npos && at > 0 && !std::isspace(static_cast<unsigned char>(code[at - 1])))
    at = code.find("create", at + 1);
  if (at == std::string::npos) return R::fail(path + ": no create statement");
  std::string statement;
  for (size_t i = at + 6; i < code.size() && code[i] != '\n'; ++i) {
    if (code[i] == '\\' && i + 1 < code.size() && code[i + 1] == '\n') {
      statement += ' ';
      ++i;
    } else {
      statement += code[i];
    }
  }
  struct Tree {
    std::string name;
    long long count = 1;
    int first = 0;  // its section 0's index in `sections`
    bool connected = false;
  };
  std::vector<Tree> trees;
  std::vector<Section> sections;
  for (size_t start = 0; start <= statement.size();) {
    size_t comma = statement.find(',', start);
    if (comma == std::string::npos) comma = statement.size();
    const std::string item = withoutSpaces(std::string_view(statement).substr(start, comma - start));
    start = comma + 1;
    const size_t bracket = item.find('[');
    Tree t;
    t.name = item.substr(0, bracket);
    if (t.name.empty()) return R::fail(path + ": create: an empty section name");
    if (bracket != std::string::npos) {
      double n = 0;
      if (item.back() != ']' ||
          !parseDouble(std::string_view(item).substr(bracket + 1, item.size() - bracket - 2), n) ||
          n != std::floor(n) || n < 1 || n > 100000)
        return R::fail(path + ": create: expected NAME[N] with N in 1..100000, got " + item);
      t.count = static_cast<long long>(n);
    }
    if (sections.empty()) {
      if (t.name != "soma" || bracket != std::string::npos)
        return R::fail(path + ": create: expected the soma first, got " + item);
      Section soma;
      soma.name = "soma";
      sections.push_back(soma);
      continue;
    }
    t.first = static_cast<int>(sections.size());
    if (static_cast<double>(sections.size()) + static_cast<double>(t.count) > 100000)
      return R::fail(path + ": create: more than 100000 sections");
    for (long long i = 0; i < t.count; ++i) {
      Section s;
      s.name = t.name + "[" + std::to_string(i) + "]";
      s.tree = t.name;
      sections.push_back(s);
    }
    trees.push_back(t);
  }
  if (trees.empty()) return R::fail(path + ": create: no neurite besides the soma");
  auto treeNamed = [&](const std::string& name) -> Tree* {
    for (Tree& t : trees)
      if (t.name == name) return &t;
    return nullptr;
  };

  // The program's statements: the soma's connections (soma connect T[0] (0), X), each tree's geometry loop
  // (T[i] {) and branching loop (T[fscan()] connect T[i] (0), fscan()), in create order.
  std::vector<std::string> geometryOrder, branchingOrder;
  size_t lineStart = 0;
  while (lineStart < code.size()) {
    size_t lineEnd = code.find('\n', lineStart);
    if (lineEnd == std::string::npos) lineEnd = code.size();
    const std::string line = trim(std::string_view(code).substr(lineStart, lineEnd - lineStart));
    lineStart = lineEnd + 1;
    const std::string flat = withoutSpaces(line);
    if (flat.size() > 4 && flat.compare(flat.size() - 4, 4, "[i]{") == 0) {
      geometryOrder.push_back(flat.substr(0, flat.size() - 4));
      continue;
    }
    const size_t connect = line.find(" connect ");
    if (connect == std::string::npos) continue;
    const std::string parent = withoutSpaces(line.substr(0, connect));
    const std::string rest = withoutSpaces(line.substr(connect + 9));
    if (parent.find("fscan()") != std::string::npos) {
      const std::string name = parent.substr(0, parent.find('['));
      if (parent != name + "[fscan()]" || rest != name + "[i](0),fscan()")
        return R::fail(path + ": not ntscable's branching statement: " + line);
      branchingOrder.push_back(name);
      continue;
    }
    const std::string suffix = "[0](0),";
    const size_t s = rest.find(suffix);
    double x = 0;
    Tree* t = s == std::string::npos ? nullptr : treeNamed(rest.substr(0, s));
    if (parent != "soma" || !t || !parseDouble(std::string_view(rest).substr(s + suffix.size()), x) ||
        !(x >= 0) || !(x <= 1))
      return R::fail(path + ": not ntscable's connection of a primary neurite to the soma: " + line);
    if (t->connected) return R::fail(path + ": " + t->name + "[0] is connected to the soma twice");
    t->connected = true;
    sections[t->first].parent = 0;
    sections[t->first].x = x;
    sections[0].children.push_back(t->first);
  }
  std::vector<std::string> createOrder;
  for (const Tree& t : trees) {
    createOrder.push_back(t.name);
    if (!t.connected) return R::fail(path + ": " + t.name + "[0] is not connected to the soma");
  }
  if (geometryOrder != createOrder || branchingOrder != createOrder)
    return R::fail(path +
                   ": not ntscable's layout: the geometry and branching loops do not follow the create "
                   "statement's trees in order");

  // The data, as geometry() reads it.
  Numbers soma(text.substr(somaAt + std::string_view(kSomaMarker).size(),
                           neuriteAt - somaAt - std::string_view(kSomaMarker).size()),
               path + ": SOMA COORDINATES AND DIAMETERS");
  long long n = 0;
  if (auto s = soma.count(n, 1, static_cast<long long>(kMaxPoints)); !s) return R::failFrom(s);
  if (auto s = readPoints(soma, n, sections[0]); !s) return R::failFrom(s);
  if (!soma.done())
    return R::fail(soma.where() + ": numbers left over after the soma's " + std::to_string(n) + " points");
  Numbers neurites(text.substr(neuriteAt + std::string_view(kNeuriteMarker).size(),
                               connectionAt - neuriteAt - std::string_view(kNeuriteMarker).size()),
                   path + ": NEURITE COORDINATES AND DIAMETERS");
  double total = static_cast<double>(n);
  for (const Tree& t : trees)
    for (long long i = 0; i < t.count; ++i) {
      long long nseg = 0;
      if (auto s = neurites.count(nseg, 1, 32767); !s) return R::failFrom(s);
      if (auto s = neurites.count(n, 1, static_cast<long long>(kMaxPoints)); !s) return R::failFrom(s);
      total += static_cast<double>(n);
      if (total > kMaxPoints) return R::fail(path + ": more than 10000000 3-D points");
      if (auto s = readPoints(neurites, n, sections[t.first + i]); !s) return R::failFrom(s);
    }
  if (!neurites.done()) return R::fail(neurites.where() + ": numbers left over after the last section");
  std::string_view connectionText = text.substr(connectionAt + std::string_view(kConnectionMarker).size());
  connectionText =
      connectionText.substr(0, std::min(connectionText.find("/*"), connectionText.find("proc ")));
  Numbers connections(connectionText, path + ": CONNECTIONS");
  for (const Tree& t : trees)
    for (long long i = 1; i < t.count; ++i) {
      long long parent = 0;
      double x = 0;
      if (auto s = connections.count(parent, 0, t.count - 1); !s) return R::failFrom(s);
      if (auto s = connections.next(x); !s) return R::failFrom(s);
      if (parent == i || !(x >= 0 && x <= 1))
        return R::fail(connections.where() + ": " + t.name + "[" + std::to_string(i) + "]: parent " +
                       std::to_string(parent) + " at " + std::to_string(x) +
                       " (expected another section, at 0..1)");
      Section& child = sections[t.first + i];
      child.parent = t.first + static_cast<int>(parent);
      child.x = x;
      sections[child.parent].children.push_back(t.first + static_cast<int>(i));
    }
  if (!connections.done())
    return R::fail(connections.where() + ": numbers left over after the last connection");

  // The SWC: the soma's middle point, its two chains, then the sections depth first (NEURON's children order:
  // the latest connected first).
  SwcCell cell;
  std::vector<std::vector<int>> ids(sections.size());
  auto add = [&](const Section& s, size_t k, int type, int parent) {
    SwcPoint p;
    p.id = static_cast<long long>(cell.points.size()) + 1;
    p.type = type;
    p.position = s.points[k];
    p.radius = s.radii[k];
    p.parent = parent;
    cell.points.push_back(p);
    return static_cast<int>(cell.points.size()) - 1;
  };
  const Section& root = sections[0];
  ids[0].assign(root.points.size(), -1);
  const size_t mid = nearestPoint(root, 0.5);
  const int rootType = sectionType(root.name, "", apicalTree);
  ids[0][mid] = add(root, mid, rootType, -1);
  for (int k = static_cast<int>(mid) - 1, prev = ids[0][mid]; k >= 0; --k)
    prev = ids[0][k] = add(root, k, rootType, prev);
  for (int k = static_cast<int>(mid) + 1, prev = ids[0][mid]; k < static_cast<int>(root.points.size()); ++k)
    prev = ids[0][k] = add(root, k, rootType, prev);
  std::vector<int> stack(root.children.begin(), root.children.end());
  size_t visited = 1;
  while (!stack.empty()) {
    const int index = stack.back();
    stack.pop_back();
    ++visited;
    const Section& s = sections[index];
    const Section& parent = sections[s.parent];
    int prev = ids[s.parent][nearestPoint(parent, s.x)];
    const int type = sectionType(s.name, s.tree, apicalTree);
    ids[index].resize(s.points.size());
    for (size_t k = 0; k < s.points.size(); ++k) prev = ids[index][k] = add(s, k, type, prev);
    stack.insert(stack.end(), s.children.begin(), s.children.end());
  }
  if (visited != sections.size())
    return R::fail(path + ": " + std::to_string(sections.size() - visited) +
                   " section(s) not connected to the soma (a cycle in " + kConnectionMarker + ")");
  SwcFile file;
  file.comments = {" converted by brainforest (neurons/ntscable_cell.h) from " +
                       path.substr(path.find_last_of('/') + 1) +
                       (apicalTree.empty() ? "" : ", apical tree " + apicalTree),
                   " units: um (SWC convention); id type x y z radius parent"};
  file.cells.push_back(std::move(cell));
  return file;
}

}  // namespace bf
