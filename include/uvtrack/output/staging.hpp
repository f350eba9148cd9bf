// Result folders that appear complete or not at all.
//
// A StagedDirectory writes into a hidden sibling of the destination (".NAME.partial-PID") and
// Commit() swaps it into place. If the object is destroyed without Commit() (an error, an
// exception), the staging folder is removed and the destination is untouched. An existing
// destination is replaced only when it is empty or holds `marker` (a file only uvtrack writes,
// e.g. resolved_scenario.yaml or report.json): --out must never delete a user's own files.
#pragma once

#include <filesystem>
#include <string>

namespace uvtrack::output {

class StagedDirectory {
 public:
  /// Throws uvtrack::Error (message says what to change) when `out` is the working directory or
  /// one of its parents, exists and is not a folder, or is a non-empty folder without `marker`.
  StagedDirectory(const std::filesystem::path& out, std::string marker);
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;

  /// The destination checks of the constructor, without creating anything: lets a command refuse a
  /// bad --out before it does any work. Throws uvtrack::Error as the constructor.
  static void CheckDestination(const std::filesystem::path& out, const std::string& marker);

  /// The folder to write into.
  const std::filesystem::path& dir() const { return dir_; }
  /// The final destination (absolute, normalised).
  const std::filesystem::path& destination() const { return out_; }
  /// Replaces the destination with the staged folder. Throws uvtrack::Interrupted (and commits
  /// nothing) once cancellation was requested (common/cancel.hpp).
  void Commit();

 private:
  std::filesystem::path out_, dir_;
  bool committed_ = false;
};

/// Writes `text` to `path` (binary, exact bytes); throws uvtrack::WriteError on failure.
void WriteTextFile(const std::filesystem::path& path, const std::string& text);

/// Renames the complete file `tmp` onto `path` (replacing it: a reader sees the old file or the
/// new one, never a part); throws uvtrack::WriteError on failure.
void MoveIntoPlace(const std::filesystem::path& tmp, const std::filesystem::path& path);

}  // namespace uvtrack::output
