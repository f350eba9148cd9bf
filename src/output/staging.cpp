#include "uvtrack/output/staging.hpp"

#include <unistd.h>

#include <fstream>
#include <system_error>

#include "uvtrack/common/error.hpp"

namespace uvtrack::output {

namespace fs = std::filesystem;

namespace {

// Normalise ("out/run1/." -> "out/run1") so the staging folder is a sibling, never a child.
fs::path Normalised(const fs::path& out) {
  fs::path p = fs::absolute(out).lexically_normal();
  while (!p.empty() && (p.filename().empty() || p.filename() == ".")) p = p.parent_path();
  return p;
}

}  // namespace

void StagedDirectory::CheckDestination(const fs::path& out, const std::string& marker) {
  const fs::path dest = Normalised(out);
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

StagedDirectory::StagedDirectory(const fs::path& out, std::string marker) {
  CheckDestination(out, marker);
  out_ = Normalised(out);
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
  if (ec) throw Error("cannot create " + dir_.string() + ": " + ec.message());
}

StagedDirectory::~StagedDirectory() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
}

void StagedDirectory::Commit() {
  std::error_code ec;
  fs::remove_all(out_, ec);
  fs::rename(dir_, out_, ec);
  if (ec) throw Error("cannot move results into " + out_.string() + ": " + ec.message());
  committed_ = true;
}

void WriteTextFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw Error("cannot write " + path.string());
  out << text;
  if (!out) throw Error("failed writing " + path.string());
}

}  // namespace uvtrack::output
