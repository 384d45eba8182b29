// Command-line arguments of one subcommand: `--key value` options and `--flag`s.
// Unknown or repeated options are errors, so typos never pass silently.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/result.h"

namespace bf::cli {

class Args {
 public:
  // `options` take a value, `flags` take none.
  static Result<Args> parse(const std::vector<std::string>& argv, const std::set<std::string>& options,
                            const std::set<std::string>& flags);
  bool has(const std::string& key) const { return values_.count(key) > 0; }
  std::string get(const std::string& key, const std::string& fallback = "") const;
  // Numbers: error names the option when the value is not a finite number.
  Result<double> number(const std::string& key, double fallback) const;
  const std::vector<std::string>& positional() const { return positional_; }

 private:
  std::map<std::string, std::string> values_;
  std::vector<std::string> positional_;
};

}  // namespace bf::cli
