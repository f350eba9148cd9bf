#include "uvtrack/output/staging.hpp"

#include <unistd.h>

#include <cstring>
#include <fstream>
#include <system_error>

#include "uvtrack/common/cancel.hpp"
#include "uvtrack/common/error.hpp"

namespace uvtrack::output {

namespace fs = std::filesystem;

namespace {

// Normalise ("out/run1/." -> "out/run1") so the staging folder is a sibling, never a child.
// The root ("/", whose parent is itself) is returned as it is.
fs::path Normalised(const fs::path& out) {
  if (out.empty()) throw Error("--out is empty; give the folder the results go to (e.g. --out out/run1)");
  fs::path p = fs::absolute(out).lexically_normal();
  while (!p.empty() && p != p.parent_path() && (p.filename().empty() || p.filename() == ".")) p = p.parent_path();
  return p;
}

/// Runs a filesystem step; a std::filesystem error (a name too long, no permission, ...) becomes
/// a uvtrack::Error naming the --out path.
template <class F>
auto Checked(const fs::path& out, const F& step) -> decltype(step()) {
  try {
    return step();
  } catch (const fs::filesystem_error& e) {
    throw Error("--out " + out.string() + ": " + e.code().message() + "; choose another folder");
  }
}

void CheckDestinationUnchecked(const fs::path& out, const std::string& marker) {
  const fs::path dest = Normalised(out);
  // Every folder name must fit the file system (255 bytes), the last one with the staging
  // folder's ".NAME.partial-PID" around it.
  constexpr std::size_t kNameMax = 255, kStagingExtra = 1 + 9 + 10;
  for (const auto& part : dest) {
    const bool last = part == dest.filename();
    if (part.string().size() + (last ? kStagingExtra : 0) > kNameMax) {
      throw Error("--out " + out.string() + ": the folder name '" + part.string().substr(0, 40) + "...' is too long (" +
                  std::to_string(part.string().size()) + " bytes; at most " +
                  std::to_string(kNameMax - (last ? kStagingExtra : 0)) + "); choose a shorter --out");
    }
  }
  const fs::path cwd = fs::current_path().lexically_normal();
  const auto rel = cwd.lexically_relative(dest);
  if (dest == dest.root_path() || (!rel.empty() && *rel.begin() != "..")) {
    throw Error("--out " + out.string() + " is the working directory or one of its parents; "
                "choose a folder below it (uvtrack replaces the --out folder)");
  }
  if (fs::exists(dest) && !fs::is_directory(dest)) {
    throw Error("output path " + dest.string() + " exists and is not a folder; choose another --out");
  }
  if (fs::is_directory(dest) && !fs::is_empty(dest) && !fs::exists(dest / marker)) {
    throw Error("output folder " + dest.string() + " exists, is not empty and is not a uvtrack result folder (no " +
                marker + "); choose another --out (uvtrack only replaces folders it wrote)");
  }
}

}  // namespace

void StagedDirectory::CheckDestination(const fs::path& out, const std::string& marker) {
  Checked(out, [&] { CheckDestinationUnchecked(out, marker); });
}

StagedDirectory::StagedDirectory(const fs::path& out, std::string marker) {
  CheckDestination(out, marker);
  out_ = Checked(out, [&] { return Normalised(out); });
  const fs::path parent = out_.parent_path();
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw Error("cannot create output folder " + parent.string() + ": " + ec.message());
  std::string staging_name = ".";
  staging_name += out_.filename().string();
  staging_name += ".partial-";
  staging_name += std::to_string(::getpid());
  dir_ = parent / staging_name;
  fs::remove_all(dir_, ec);
  fs::create_directories(dir_, ec);
  if (ec) throw Error("cannot create " + dir_.string() + ": " + ec.message() + "; choose another --out");
}

StagedDirectory::~StagedDirectory() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
}

void StagedDirectory::Commit() {
  // After Ctrl-C / SIGTERM nothing is committed: the destructor removes the staging folder.
  if (CancelRequested()) throw Interrupted(CancelSignal());
  std::error_code ec;
  fs::remove_all(out_, ec);
  fs::rename(dir_, out_, ec);
  if (ec) throw Error("cannot move results into " + out_.string() + ": " + ec.message());
  committed_ = true;
}

void WriteTextFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw WriteError("cannot write " + path.string() + ": " + std::strerror(errno));
  out << text;
  out.close();  // flushes: a full disk shows here, not in a later reader
  if (!out) throw WriteError("failed writing " + path.string() + ": " + std::strerror(errno) + " (disk full?)");
}

void MoveIntoPlace(const fs::path& tmp, const fs::path& path) {
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw WriteError("cannot move " + tmp.string() + " into place as " + path.string() + ": " + ec.message());
}

}  // namespace uvtrack::output
