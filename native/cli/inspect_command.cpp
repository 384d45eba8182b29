// `brainforest inspect FILE`: a JSON summary of any BrainForest file.  The
// kind is detected from the content (the "format" key of JSON files); each
// kind has its own summarizer, so adding one is adding a row to kKinds.
#include <cstdio>
#include <string>

#include "cli/args.h"
#include "cli/commands.h"
#include "contours/contour_stack_io.h"
#include "core/json.h"
#include "io/file_io.h"

namespace bf::cli {
namespace {

const char* kInspectUsage =
    "usage: brainforest inspect FILE\n"
    "Validates FILE and prints a one-line JSON summary of it on stdout.\n"
    "Known kinds: contour stacks (brainforest-contours v1).\n";

Result<Json> inspectContours(const std::string& text) {
  auto stack = parseContourStack(text);
  if (!stack) return Result<Json>::failFrom(stack);
  return summarizeContourStack(*stack);
}

struct Kind {
  const char* format;  // value of the "format" key
  Result<Json> (*summarize)(const std::string& text);
};

const Kind kKinds[] = {
    {"brainforest-contours", inspectContours},
};

}  // namespace

int runInspect(const Argv& argv) {
  auto args = Args::parse(argv, {}, {"help"});
  if (!args) return fail("inspect: " + args.message() + "\n" + kInspectUsage);
  if (args->has("help")) {
    std::fputs(kInspectUsage, stdout);
    return 0;
  }
  if (args->positional().size() != 1) return fail(std::string("inspect: expected one FILE\n") + kInspectUsage);
  const std::string path = args->positional().front();
  auto text = io::readTextFile(path);
  if (!text) return fail(text.message());

  auto json = parseJson(*text);
  if (!json) return fail(path + ": not JSON: " + json.message());
  const Json* format = json->isObject() ? json->find("format") : nullptr;
  if (!format || !format->isString()) return fail(path + ": unknown kind of file (no \"format\" key)");
  for (const Kind& kind : kKinds) {
    if (format->asString() != kind.format) continue;
    auto summary = kind.summarize(*text);
    if (!summary) return fail(path + ": " + summary.message());
    std::printf("%s\n", summary->dump().c_str());
    return 0;
  }
  return fail(path + ": unknown format \"" + format->asString() + "\"");
}

}  // namespace bf::cli
