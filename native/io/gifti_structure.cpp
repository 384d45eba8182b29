// GIFTI element structure check (see header): a scan of the markup, not an XML parser — comments,
// processing instructions, the DOCTYPE and CDATA sections are skipped; every other tag is named and
// matched against a stack.
#include "io/gifti_structure.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <vector>

namespace bf::io {
namespace {

// GIFTI 1.0's elements and the element each may appear in ("" = the root).
// The leaves hold text: one CDATA section or plain text, not both, not even
// white space beside the CDATA (libgiftiio crashes on a Name of CDATA followed
// by text or tabs, fuzzer findings); the others hold elements and white space only.
struct ElementRule {
  std::string_view name, parent1, parent2;
};
bool isLeaf(std::string_view name) {
  return name == "Name" || name == "Value" || name == "Label" || name == "DataSpace" || name == "TransformedSpace" ||
         name == "MatrixData" || name == "Data";
}
constexpr std::array<ElementRule, 13> kElements = {{{"GIFTI", "", ""},
                                                   {"MetaData", "GIFTI", "DataArray"},
                                                   {"MD", "MetaData", ""},
                                                   {"Name", "MD", ""},
                                                   {"Value", "MD", ""},
                                                   {"LabelTable", "GIFTI", ""},
                                                   {"Label", "LabelTable", ""},
                                                   {"DataArray", "GIFTI", ""},
                                                   {"CoordinateSystemTransformMatrix", "DataArray", ""},
                                                   {"DataSpace", "CoordinateSystemTransformMatrix", ""},
                                                   {"TransformedSpace", "CoordinateSystemTransformMatrix", ""},
                                                   {"MatrixData", "CoordinateSystemTransformMatrix", ""},
                                                   {"Data", "DataArray", ""}}};

// The DTD's counts: (element, child, least, most); children not listed may repeat freely.
struct CountRule {
  std::string_view parent, child;
  int least, most;
};
constexpr std::array<CountRule, 9> kCounts = {{{"GIFTI", "MetaData", 0, 1},
                                               {"GIFTI", "LabelTable", 0, 1},
                                               {"MD", "Name", 1, 1},
                                               {"MD", "Value", 1, 1},
                                               {"DataArray", "MetaData", 0, 1},
                                               {"DataArray", "Data", 1, 1},
                                               {"CoordinateSystemTransformMatrix", "DataSpace", 1, 1},
                                               {"CoordinateSystemTransformMatrix", "TransformedSpace", 1, 1},
                                               {"CoordinateSystemTransformMatrix", "MatrixData", 1, 1}}};

// The first count `children` of `parent` breaks, as a message, or "".
std::string countProblem(std::string_view parent, const std::vector<std::string_view>& children) {
  for (const CountRule& r : kCounts) {
    if (r.parent != parent) continue;
    const int n = static_cast<int>(std::count(children.begin(), children.end(), r.child));
    if (n < r.least) return "<" + std::string(parent) + "> has no <" + std::string(r.child) + ">";
    if (n > r.most) return "<" + std::string(parent) + "> has more than one <" + std::string(r.child) + ">";
  }
  return "";
}

bool space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

bool nameChar(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
         c == '.' || c == ':';
}

}  // namespace

Result<GiftiStructure> checkGiftiStructure(std::string_view xml, const std::string& path) {
  using R = Result<GiftiStructure>;
  GiftiStructure out;
  std::vector<std::string_view> open;
  std::vector<std::vector<std::string_view>> children;  // per open element (libgiftiio leaks a second <Value>)
  int line = 1, roots = 0;
  size_t lineCounted = 0;
  auto lineAt = [&](size_t pos) {
    line += static_cast<int>(std::count(xml.begin() + lineCounted, xml.begin() + pos, '\n'));
    lineCounted = pos;
    return line;
  };
  auto fail = [&](size_t pos, const std::string& problem) {
    return R::fail(path + ": line " + std::to_string(lineAt(pos)) + ": " + problem);
  };
  // Skips from `pos` past `end`; npos when it never comes.
  auto skipPast = [&](size_t pos, std::string_view end) {
    const size_t at = xml.find(end, pos);
    return at == std::string_view::npos ? at : at + end.size();
  };
  // Per open leaf: CDATA sections and whether plain text was seen.
  int cdata = 0;
  bool text = false;
  int labelColours = -1;  // the first label's colour attributes: 0 none, 15 all four
  auto textUpTo = [&](size_t from, size_t to) {
    for (size_t i = from; i < to; ++i)
      if (!space(xml[i])) return true;
    return false;
  };
  size_t pos = 0, after = 0;
  while ((pos = xml.find('<', pos)) != std::string_view::npos) {
    if (textUpTo(after, pos)) {
      if (open.empty()) return fail(after, "text outside the GIFTI element");
      if (!isLeaf(open.back())) return fail(after, "text inside <" + std::string(open.back()) + ">");
    }
    // Next to a CDATA section even white space counts as text: libgiftiio crashes on it.
    if (pos > after && !open.empty() && isLeaf(open.back())) text = true;
    const std::string_view rest = xml.substr(pos);
    size_t next;
    if (rest.substr(0, 4) == "<!--") {
      next = skipPast(pos + 4, "-->");
    } else if (rest.substr(0, 9) == "<![CDATA[") {
      if (open.empty()) return fail(pos, "character data outside the GIFTI element");
      if (!isLeaf(open.back())) return fail(pos, "character data inside <" + std::string(open.back()) + ">");
      ++cdata;
      next = skipPast(pos + 9, "]]>");
    } else if (rest.substr(0, 2) == "<?") {
      next = skipPast(pos + 2, "?>");
    } else if (rest.substr(0, 2) == "<!") {
      if (!open.empty() || roots) return fail(pos, "markup declaration inside the document");
      next = skipPast(pos + 2, ">");
    } else {
      const bool closing = rest.size() > 1 && rest[1] == '/';
      size_t n = closing ? 2 : 1;
      const size_t nameStart = n;
      while (n < rest.size() && nameChar(rest[n])) ++n;
      const std::string_view name = rest.substr(nameStart, n - nameStart);
      if (name.empty()) return fail(pos, "a '<' that starts no element");
      const auto rule = std::find_if(kElements.begin(), kElements.end(),
                                     [&](const ElementRule& r) { return r.name == name; });
      if (rule == kElements.end()) return fail(pos, "element <" + std::string(name) + "> is not a GIFTI 1.0 element");
      // The tag ends at the first '>' outside a quoted attribute value.
      size_t end = nameStart + name.size();
      if (closing) {
        while (end < rest.size() && space(rest[end])) ++end;
        if (end < rest.size() && rest[end] != '>') return fail(pos, "malformed close tag </" + std::string(name) + ">");
      } else if (end < rest.size() && !space(rest[end]) && rest[end] != '>' && rest[end] != '/') {
        return fail(pos, "malformed tag <" + std::string(name) + ">");
      }
      char quote = 0;
      while (end < rest.size() && (quote || rest[end] != '>')) {
        if (quote && rest[end] == quote) quote = 0;
        else if (!quote && (rest[end] == '"' || rest[end] == '\'')) quote = rest[end];
        else if (!quote && rest[end] == '<') return fail(pos, "tag <" + std::string(name) + " is never closed by '>'");
        ++end;
      }
      if (end >= rest.size()) return fail(pos, "tag <" + std::string(name) + " is never closed by '>'");
      end += pos;
      const bool empty = !closing && xml[end - 1] == '/';
      if (!closing && name == "Label") {
        // libgiftiio sizes its colour array from the labels it counts: a label without a key, with some of
        // the four colour attributes, or with other ones than the first label, makes our read of that
        // array overrun it (fuzzer findings).  So: the attributes GIFTI defines, a key, colours all or none.
        int mask = 0, keys = 0;
        std::array<float, 4> rgba{0, 0, 0, 1};
        const std::string_view tag = xml.substr(pos, end - pos);
        size_t a = 1 + name.size();
        while (true) {
          while (a < tag.size() && space(tag[a])) ++a;
          if (a >= tag.size() || tag[a] == '/') break;
          const size_t start = a;
          while (a < tag.size() && nameChar(tag[a])) ++a;
          const std::string_view attribute = tag.substr(start, a - start);
          while (a < tag.size() && space(tag[a])) ++a;
          if (attribute.empty() || a >= tag.size() || tag[a] != '=') return fail(pos, "malformed attribute in <Label>");
          ++a;
          while (a < tag.size() && space(tag[a])) ++a;
          const char q = a < tag.size() ? tag[a] : 0;
          const size_t close = (q == '"' || q == '\'') ? tag.find(q, a + 1) : std::string_view::npos;
          if (close == std::string_view::npos) return fail(pos, "malformed attribute in <Label>");
          const std::string value(tag.substr(a + 1, close - a - 1));
          a = close + 1;
          static constexpr std::string_view kColours[4] = {"Red", "Green", "Blue", "Alpha"};
          const auto colour = std::find(std::begin(kColours), std::end(kColours), attribute);
          if (colour != std::end(kColours)) {
            const int bit = 1 << (colour - std::begin(kColours));
            if (mask & bit) return fail(pos, "<Label> repeats " + std::string(attribute));
            mask |= bit;
            char* stop = nullptr;
            const double v = std::strtod(value.c_str(), &stop);
            if (value.empty() || *stop != '\0' || !std::isfinite(v))
              return fail(pos, "<Label> " + std::string(attribute) + "=\"" + value + "\" is not a number");
            rgba[colour - std::begin(kColours)] = static_cast<float>(v);
          } else if (attribute == "Key" || attribute == "Index") {
            ++keys;
          } else {
            return fail(pos, "<Label> has an attribute GIFTI does not define: " + std::string(attribute));
          }
        }
        if (keys != 1) return fail(pos, "<Label> needs one Key attribute");
        if (mask != 0 && mask != 15)
          return fail(pos, "<Label> gives some of Red, Green, Blue and Alpha but not all four");
        if (labelColours < 0) labelColours = mask;
        if (mask != labelColours)
          return fail(pos, "<Label> " + std::string(mask ? "gives" : "lacks") +
                               " the colour attributes the first label " + (mask ? "lacks" : "gives"));
        ++out.labels;
        out.labelColours = mask == 15;
        if (mask) out.colours.push_back(rgba);
      }
      if (closing) {
        if (open.empty()) return fail(pos, "</" + std::string(name) + "> closes nothing");
        if (open.back() != name)
          return fail(pos, "</" + std::string(name) + "> closes <" + std::string(open.back()) + ">");
        if (cdata > 1 || (cdata && text))
          return fail(pos, "<" + std::string(name) + "> mixes " +
                               (cdata > 1 ? std::string("CDATA sections") : std::string("CDATA and text")));
        if (const std::string p = countProblem(name, children.back()); !p.empty()) return fail(pos, p);
        open.pop_back();
        children.pop_back();
      } else {
        const std::string_view parent = open.empty() ? std::string_view() : open.back();
        if (open.empty() && name != "GIFTI")
          return fail(pos, "the root element is <" + std::string(name) + ">, not <GIFTI>");
        if (open.empty() && ++roots > 1) return fail(pos, "a second root element");
        if (!open.empty() && parent != rule->parent1 && parent != rule->parent2)
          return fail(pos, "<" + std::string(name) + "> inside <" + std::string(parent) + ">");
        if (!children.empty()) children.back().push_back(name);
        if (empty) {
          if (const std::string p = countProblem(name, {}); !p.empty()) return fail(pos, p);
        } else {
          open.push_back(name);
          children.emplace_back();
        }
        cdata = 0;
        text = false;
      }
      next = end + 1;
    }
    if (next == std::string_view::npos) return fail(pos, "markup that never ends");
    pos = after = next;
  }
  if (!open.empty()) return fail(xml.size(), "<" + std::string(open.back()) + "> is never closed");
  if (textUpTo(after, xml.size())) return fail(after, "text outside the GIFTI element");
  if (!roots) return fail(xml.size(), "no <GIFTI> element");
  return out;
}

}  // namespace bf::io
