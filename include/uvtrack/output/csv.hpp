// log.csv: the run log as comma-separated text (docs/outputs.md, "log.csv").
//
// Format (fixed so that the same scenario and seed give the same file, byte for byte):
//  - UTF-8, '\n' line ends, one header row with the column names, then one row per log row;
//  - only the deterministic columns of the log (sim::Log::deterministic), in log order;
//  - a header field is quoted ("...", inner quotes doubled, RFC 4180) only when it contains a
//    comma or a double quote; names with a line break or empty names are refused;
//  - every number is the shortest decimal string that reads back as the same double
//    (std::to_chars without precision: locale independent, uniquely defined by the C++ standard),
//    e.g. 0.1, -0, 1e+300, 5e-324; non-finite values are written nan, inf, -inf.
#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "uvtrack/sim/log.hpp"

namespace uvtrack::output {

/// Writes the deterministic columns of `log` to `path` (created or overwritten).
/// Throws uvtrack::Error when the file cannot be written or a column name cannot be represented.
void WriteLogCsv(const sim::Log& log, const std::filesystem::path& path);

/// The same file written incrementally, for a log that arrives in chunks (a streamed run,
/// sim::LogSink): the header when built, the rows of each chunk on Append, in order. The bytes
/// equal WriteLogCsv's of the concatenated chunks. Throws as WriteLogCsv; a failed write throws
/// uvtrack::WriteError. Destroying an unclosed writer closes the file without checking.
class LogCsvWriter {
 public:
  /// Opens `path` and writes the header of `columns`' deterministic columns.
  LogCsvWriter(const sim::Log& columns, std::filesystem::path path);
  ~LogCsvWriter();
  LogCsvWriter(const LogCsvWriter&) = delete;
  LogCsvWriter& operator=(const LogCsvWriter&) = delete;
  /// Appends every row of `rows` (same columns as at construction).
  void Append(const sim::Log& rows);
  /// Writes what is buffered and closes the file; checked.
  void Close();
  /// Bytes handed to the file so far (header included).
  std::uint64_t bytes_written() const { return bytes_; }
  /// Bytes formatted so far, written or still buffered.
  std::uint64_t bytes_buffered() const { return bytes_ + buf_.size(); }

 private:
  void Flush();
  std::filesystem::path path_;
  std::FILE* file_ = nullptr;
  std::vector<int> cols_;
  std::string buf_;
  std::uint64_t bytes_ = 0;
};

/// Reads a file in the format above (strict). Every column of the result is marked deterministic.
/// Throws uvtrack::Error "<file>:<line>: ..." on a malformed header, a row with the wrong number of
/// fields, an empty field, a field that is not a complete number, a blank line or duplicate names.
/// A header with no data rows gives a log with zero rows. A '\r' before '\n' and a leading UTF-8
/// byte order mark are accepted.
sim::Log ReadLogCsv(const std::filesystem::path& path);
/// Same, from the file's text; `file_label` stands for the path in messages.
sim::Log ParseLogCsv(std::string_view text, const std::string& file_label);

/// Appends the CSV spelling of `v` (shortest round-trip decimal; nan, inf, -inf) to `out`.
void AppendCsvNumber(std::string* out, double v);

}  // namespace uvtrack::output
