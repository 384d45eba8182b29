// Parsing of subcommand options (see args.h).
#include "cli/args.h"

#include <cmath>
#include <cstdlib>

namespace bf::cli {

Result<Args> Args::parse(const std::vector<std::string>& argv, const std::set<std::string>& options,
                         const std::set<std::string>& flags) {
  Args args;
  for (size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a.rfind("--", 0) != 0 || a == "--") {
      args.positional_.push_back(a);
      continue;
    }
    std::string key = a.substr(2), value;
    bool inlineValue = false;
    if (auto eq = key.find('='); eq != std::string::npos) {
      value = key.substr(eq + 1);
      key = key.substr(0, eq);
      inlineValue = true;
    }
    if (args.values_.count(key)) return Result<Args>::fail("option --" + key + " given twice");
    if (flags.count(key)) {
      if (inlineValue) return Result<Args>::fail("option --" + key + " takes no value");
      args.values_[key] = "1";
    } else if (options.count(key)) {
      if (!inlineValue) {
        if (i + 1 >= argv.size()) return Result<Args>::fail("option --" + key + " needs a value");
        value = argv[++i];
      }
      args.values_[key] = value;
    } else {
      return Result<Args>::fail("unknown option --" + key);
    }
  }
  return args;
}

std::string Args::get(const std::string& key, const std::string& fallback) const {
  auto it = values_.find(key);
  return it == values_.end() ? fallback : it->second;
}

Result<double> Args::number(const std::string& key, double fallback) const {
  auto it = values_.find(key);
  if (it == values_.end()) return fallback;
  char* end = nullptr;
  double v = std::strtod(it->second.c_str(), &end);
  if (it->second.empty() || *end != '\0' || !std::isfinite(v))
    return Result<double>::fail("option --" + key + ": '" + it->second + "' is not a number");
  return v;
}

}  // namespace bf::cli
