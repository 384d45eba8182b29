// Whole-file reading and crash-safe writing: outputs are written to a
// temporary file beside the target and renamed into place, so a failed or
// interrupted command never leaves a half-written file.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/result.h"

namespace bf::io {

Result<std::string> readTextFile(const std::string& path);

// JSON files that a reader parses into a document tree (core/json.h: about 8-12 bytes of memory per byte of
// text) are refused above a size limit, with one line naming the file, its size and the limit, instead of
// the program running out of memory: model.json, anatomy.json, macro_elements.json, GRID/PTS JSON, build
// reports.  Contour stacks are read as a stream (contour_stack_io.h) and have no limit.  The limit is
// kDefaultJsonLimitMb (MB = 10^6 bytes) unless the global option `--max-json-mb N` (main.cpp) sets it.
constexpr double kDefaultJsonLimitMb = 512;
void setJsonLimitMb(double mb);
double jsonLimitMb();
// "PATH: 612.3 MB is over the 512 MB limit of a JSON file read whole (--max-json-mb N raises it)".
[[nodiscard]] Status checkJsonSize(const std::string& path, size_t bytes);
// readTextFile of a file checked against the limit first (by its size on disk, before reading it).
Result<std::string> readJsonFile(const std::string& path);
Status writeFileAtomic(const std::string& path, const std::string& bytes);

// For writers that need a path of their own (niftiio): write to tempPathFor(p),
// then commitTempFile(temp, p) renames it (or removes it on failure).
std::string tempPathFor(const std::string& path);
Status commitTempFile(const std::string& temp, const std::string& path);
void discardTempFile(const std::string& temp);

// A whole folder written at once (a drawer tree of `brainforest neurons`): `files` (paths relative to `dir`,
// their bytes) are written into a temporary folder beside `dir`, which is then renamed over `dir`.  An
// earlier `dir` is replaced only if it is empty or holds `marker` (the folder's own index file, so that a
// mistyped --out never deletes a folder of other files); on any error `dir` is left as it was.
Status writeDirectoryAtomic(const std::string& dir, const std::vector<std::pair<std::string, std::string>>& files,
                            const std::string& marker);

// A stage's output files (anatomy, macro elements, elements) written into DIR/.STAGE-partial and, once every
// one of them is, each renamed over its old version in DIR (which may hold other files: those stay).  A failure
// before commit() leaves DIR's earlier files as they were and the destructor removes the partial folder; a kill
// leaves it for removeStaleTemporaries.
class StagedFiles {
 public:
  [[nodiscard]] static Result<StagedFiles> open(const std::string& dir, const std::string& stage);
  StagedFiles(StagedFiles&& other) noexcept;
  StagedFiles& operator=(StagedFiles&&) = delete;
  StagedFiles(const StagedFiles&) = delete;
  ~StagedFiles();
  // Where to write DIR/name for now; commit() moves it into place.
  std::string path(const std::string& name);
  // Renames every file asked for by path(), in that order; names the one that could not be moved.
  [[nodiscard]] Status commit();

 private:
  StagedFiles(std::string dir, std::string tmp) : dir_(std::move(dir)), tmp_(std::move(tmp)) {}
  std::string dir_, tmp_;
  std::vector<std::string> names_;
};

// Create a directory and its parents; fine if it exists.
Status makeDirectories(const std::string& path);

// Remove those of `paths` that exist (files, or empty directories); returns the ones removed, in
// order.  For outputs a run did not produce this time, so that a file of an earlier run does not
// pass for current.  Fails, naming the path, if one exists and cannot be removed (the ones before
// it are removed then).
Result<std::vector<std::string>> removeIfPresent(const std::vector<std::string>& paths);

// Under `dir` (recursively), the temporaries a killed run left: files named by tempPathFor
// (".NAME.tmpPID[.ext]"), writeDirectoryAtomic's ".NAME.partialPID" / ".NAME.oldPID" folders and the stage
// writers' ".STAGE-partial" folders.  Removed at the start of `build`, so that a run after a kill leaves no
// trace of it; returns what was removed (nothing else is touched: only names of these shapes, hidden).
std::vector<std::string> removeStaleTemporaries(const std::string& dir);

}  // namespace bf::io
