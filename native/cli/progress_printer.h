// Progress lines on stderr for long steps ("[segment] white solid 40%"),
// printed when the stage changes or every 10 %, so logs stay short.
#pragma once

#include <cstdio>
#include <string>

#include "core/result.h"

namespace bf::cli {

class ProgressPrinter {
 public:
  explicit ProgressPrinter(std::string command, bool quiet = false) : command_(std::move(command)), quiet_(quiet) {}
  Progress progress() { return Progress{&ProgressPrinter::callback, this}; }

 private:
  static void callback(void* self, const char* stage, double fraction) {
    auto* p = static_cast<ProgressPrinter*>(self);
    if (p->quiet_) return;
    int decile = static_cast<int>(fraction * 10);
    if (p->stage_ == stage && decile <= p->decile_) return;
    p->stage_ = stage;
    p->decile_ = decile;
    std::fprintf(stderr, "[%s] %s %d%%\n", p->command_.c_str(), stage, decile * 10);
  }
  std::string command_, stage_;
  int decile_ = -1;
  bool quiet_;
};

}  // namespace bf::cli
