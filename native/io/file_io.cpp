// Whole-file reading and write-then-rename output (see file_io.h).
#include "io/file_io.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

namespace bf::io {

Result<std::string> readTextFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Result<std::string>::fail(path + ": cannot open: " + std::strerror(errno));
  // A regular file: one read into a string of its size (a stringstream copies a large file three times).
  std::error_code ec;
  if (std::filesystem::is_regular_file(path, ec)) {
    const auto size = std::filesystem::file_size(path, ec);
    if (!ec) {
      std::string bytes(static_cast<size_t>(size), '\0');
      in.read(bytes.data(), static_cast<std::streamsize>(size));
      if (in.gcount() == static_cast<std::streamsize>(size) && in.peek() == std::char_traits<char>::eof()) return bytes;
      in.clear();
      in.seekg(0);  // the file changed while read: read it as a stream
    }
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return Result<std::string>::fail(path + ": read error");
  return ss.str();
}

namespace {
double gJsonLimitMb = kDefaultJsonLimitMb;
}  // namespace

void setJsonLimitMb(double mb) { gJsonLimitMb = mb; }
double jsonLimitMb() { return gJsonLimitMb; }

Status checkJsonSize(const std::string& path, size_t bytes) {
  if (static_cast<double>(bytes) <= gJsonLimitMb * 1e6) return Status::ok();
  char size[64], limit[64];
  std::snprintf(size, sizeof size, "%.1f", static_cast<double>(bytes) / 1e6);
  std::snprintf(limit, sizeof limit, "%g", gJsonLimitMb);
  return Status::fail(path + ": " + size + " MB is over the " + limit +
                      " MB limit of a JSON file read whole (--max-json-mb N raises it)");
}

Result<std::string> readJsonFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_regular_file(path, ec)) {
    const auto size = std::filesystem::file_size(path, ec);
    if (!ec)
      if (Status s = checkJsonSize(path, static_cast<size_t>(size)); !s) return Result<std::string>::failFrom(s);
  }
  auto text = readTextFile(path);
  if (text)
    if (Status s = checkJsonSize(path, text->size()); !s) return Result<std::string>::failFrom(s);  // a pipe, a grown file
  return text;
}

std::string tempPathFor(const std::string& path) {
  std::filesystem::path p(path);
  std::string name = "." + p.filename().string() + ".tmp" + std::to_string(::getpid());
  // Keep the extension last: niftiio chooses compression from it.
  std::string ext;
  for (const char* e : {".nii.gz", ".json", ".nii"}) {
    std::string s = p.filename().string();
    if (s.size() > std::strlen(e) && s.compare(s.size() - std::strlen(e), std::string::npos, e) == 0) {
      ext = e;
      break;
    }
  }
  if (!ext.empty()) name = "." + p.filename().string() + ".tmp" + std::to_string(::getpid()) + ext;
  return (p.parent_path() / name).string();
}

Status commitTempFile(const std::string& temp, const std::string& path) {
  std::error_code ec;
  std::filesystem::rename(temp, path, ec);
  if (ec) {
    std::filesystem::remove(temp, ec);
    return Status::fail(path + ": cannot write: " + ec.message());
  }
  return Status::ok();
}

void discardTempFile(const std::string& temp) {
  std::error_code ec;
  std::filesystem::remove(temp, ec);
}

Status writeFileAtomic(const std::string& path, const std::string& bytes) {
  std::string temp = tempPathFor(path);
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) return Status::fail(path + ": cannot write: " + std::strerror(errno));
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) {
      discardTempFile(temp);
      return Status::fail(path + ": write error");
    }
  }
  return commitTempFile(temp, path);
}

Status makeDirectories(const std::string& path) {
  if (path.empty()) return Status::ok();
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec) return Status::fail(path + ": cannot create directory: " + ec.message());
  return Status::ok();
}

Result<std::vector<std::string>> removeIfPresent(const std::vector<std::string>& paths) {
  std::vector<std::string> removed;
  for (const std::string& path : paths) {
    std::error_code ec;
    const auto status = std::filesystem::symlink_status(path, ec);
    if (ec || !std::filesystem::exists(status)) continue;
    if (!std::filesystem::remove(path, ec) || ec)
      return Result<std::vector<std::string>>::fail(
          path + ": cannot remove: " + (ec ? ec.message() : std::string("not removed")));
    removed.push_back(path);
  }
  return removed;
}

Status writeDirectoryAtomic(const std::string& dir, const std::vector<std::pair<std::string, std::string>>& files,
                            const std::string& marker) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path target = fs::path(dir).lexically_normal();
  if (target.filename().empty()) target = target.parent_path();  // "out/" -> "out"
  const bool exists = fs::exists(target, ec);
  if (exists) {
    if (!fs::is_directory(target, ec)) return Status::fail(dir + ": exists and is not a folder");
    if (!fs::is_empty(target, ec) && !fs::exists(target / marker, ec))
      return Status::fail(dir + ": not empty and holds no " + marker + ": refusing to replace it");
  }
  const std::string suffix = std::to_string(::getpid());
  const fs::path temp = target.parent_path() / ("." + target.filename().string() + ".partial" + suffix);
  const fs::path old = target.parent_path() / ("." + target.filename().string() + ".old" + suffix);
  fs::remove_all(temp, ec);
  auto fail = [&](const std::string& message) {
    fs::remove_all(temp, ec);
    return Status::fail(message);
  };
  if (!target.parent_path().empty()) {
    fs::create_directories(target.parent_path(), ec);
    if (ec) return Status::fail(dir + ": cannot create its parent folder: " + ec.message());
  }
  fs::create_directories(temp, ec);
  if (ec) return fail(dir + ": cannot create " + temp.string() + ": " + ec.message());
  for (const auto& [relative, bytes] : files) {
    const fs::path p = temp / relative;
    fs::create_directories(p.parent_path(), ec);
    if (ec) return fail(dir + ": cannot create " + p.parent_path().string() + ": " + ec.message());
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) return fail((target / relative).string() + ": cannot write");
  }
  if (exists) {
    fs::rename(target, old, ec);
    if (ec) return fail(dir + ": cannot move the earlier folder aside: " + ec.message());
  }
  fs::rename(temp, target, ec);
  if (ec) {
    std::error_code back;
    if (exists) fs::rename(old, target, back);
    return fail(dir + ": cannot move into place: " + ec.message());
  }
  if (exists) fs::remove_all(old, ec);
  return Status::ok();
}

Result<StagedFiles> StagedFiles::open(const std::string& dir, const std::string& stage) {
  if (auto s = makeDirectories(dir); !s) return Result<StagedFiles>::failFrom(s);
  StagedFiles staged(dir, dir + "/." + stage + "-partial");
  std::error_code ec;
  std::filesystem::remove_all(staged.tmp_, ec);
  if (auto s = makeDirectories(staged.tmp_); !s) return Result<StagedFiles>::failFrom(s);
  return staged;
}

StagedFiles::StagedFiles(StagedFiles&& other) noexcept
    : dir_(std::move(other.dir_)), tmp_(std::exchange(other.tmp_, std::string())), names_(std::move(other.names_)) {}

StagedFiles::~StagedFiles() {
  if (tmp_.empty()) return;
  std::error_code ec;
  std::filesystem::remove_all(tmp_, ec);
}

std::string StagedFiles::path(const std::string& name) {
  names_.push_back(name);
  return tmp_ + "/" + name;
}

Status StagedFiles::commit() {
  std::error_code ec;
  for (const std::string& name : names_) {
    std::filesystem::rename(tmp_ + "/" + name, dir_ + "/" + name, ec);
    if (ec) return Status::fail(dir_ + "/" + name + ": cannot move into place: " + ec.message());
  }
  return Status::ok();
}

namespace {

// ".NAME" + marker + digits (+ anything: an extension): the shapes tempPathFor and writeDirectoryAtomic make.
bool markedWithPid(const std::string& name, const std::string& marker) {
  for (size_t at = name.find(marker, 1); at != std::string::npos; at = name.find(marker, at + 1)) {
    const size_t digits = at + marker.size();
    if (digits < name.size() && std::isdigit(static_cast<unsigned char>(name[digits]))) return true;
  }
  return false;
}

bool isStaleTemporary(const std::string& name) {
  if (name.size() < 2 || name[0] != '.') return false;
  if (markedWithPid(name, ".tmp") || markedWithPid(name, ".partial") || markedWithPid(name, ".old")) return true;
  const std::string suffix = "-partial";
  return name.size() > suffix.size() + 1 && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

std::vector<std::string> removeStaleTemporaries(const std::string& dir) {
  namespace fs = std::filesystem;
  std::vector<std::string> found;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return found;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (!isStaleTemporary(it->path().filename().string())) continue;
    found.push_back(it->path().string());
    if (it->is_directory(ec)) it.disable_recursion_pending();
  }
  std::sort(found.begin(), found.end());
  std::vector<std::string> removed;
  for (const std::string& path : found)
    if (fs::remove_all(path, ec) > 0 && !ec) removed.push_back(path);
  return removed;
}

}  // namespace bf::io
