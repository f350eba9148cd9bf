#include "uvtrack/output/csv.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string_view>
#include <unordered_set>
#include <vector>

#include "uvtrack/common/error.hpp"
#include "uvtrack/common/text_file.hpp"

namespace uvtrack::output {

namespace {

std::string Where(const std::string& label, std::size_t line) { return label + ":" + std::to_string(line) + ": "; }

bool NeedsQuotes(std::string_view name) {
  return name.find(',') != std::string_view::npos || name.find('"') != std::string_view::npos;
}

void AppendHeaderField(std::string* out, std::string_view name) {
  if (!NeedsQuotes(name)) {
    out->append(name);
    return;
  }
  out->push_back('"');
  for (char c : name) {
    if (c == '"') out->push_back('"');
    out->push_back(c);
  }
  out->push_back('"');
}

void WriteChunk(std::FILE* f, const std::string& buf, const std::filesystem::path& path) {
  if (!buf.empty() && std::fwrite(buf.data(), 1, buf.size(), f) != buf.size()) {
    throw WriteError("cannot write " + path.string() + ": " + std::strerror(errno));
  }
}

// Splits the header line into fields (RFC 4180 quoting, no line breaks inside fields).
std::vector<std::string> ParseHeader(std::string_view line, const std::string& path) {
  std::vector<std::string> fields;
  std::size_t i = 0;
  for (;;) {
    std::string field;
    if (i < line.size() && line[i] == '"') {
      ++i;
      bool closed = false;
      while (i < line.size()) {
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            field.push_back('"');
            i += 2;
          } else {
            ++i;
            closed = true;
            break;
          }
        } else {
          field.push_back(line[i++]);
        }
      }
      if (!closed) throw Error(Where(path, 1) + "unterminated quoted column name in the header");
      if (i < line.size() && line[i] != ',') {
        throw Error(Where(path, 1) + "unexpected character after the quoted column name \"" + field + "\"");
      }
    } else {
      const std::size_t end = std::min(line.find(',', i), line.size());
      field.assign(line.substr(i, end - i));
      if (field.find('"') != std::string::npos) {
        throw Error(Where(path, 1) + "column name '" + field + "' contains a quote but is not quoted");
      }
      i = end;
    }
    if (field.empty()) {
      throw Error(Where(path, 1) + "empty column name (header field " + std::to_string(fields.size() + 1) + ")");
    }
    fields.push_back(std::move(field));
    if (i >= line.size()) break;
    ++i;  // the comma
    if (i == line.size()) {
      throw Error(Where(path, 1) + "empty column name (header field " + std::to_string(fields.size() + 1) + ")");
    }
  }
  return fields;
}

}  // namespace

void AppendCsvNumber(std::string* out, double v) {
  if (std::isnan(v)) {
    out->append("nan");  // one spelling regardless of the NaN's sign bit or payload
    return;
  }
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest round trip; "inf", "-inf"
  UVTRACK_CHECK(r.ec == std::errc(), "to_chars failed");
  out->append(buf, r.ptr);
}

LogCsvWriter::LogCsvWriter(const sim::Log& log, std::filesystem::path path) : path_(std::move(path)) {
  for (int c = 0; c < log.num_columns(); ++c) {
    if (!log.deterministic(c)) continue;
    const std::string& name = log.names()[c];
    if (name.empty()) throw Error("cannot write " + path_.string() + ": log column " + std::to_string(c) + " has no name");
    if (name.find_first_of("\r\n") != std::string::npos) {
      throw Error("cannot write " + path_.string() + ": log column name '" + name + "' contains a line break");
    }
    cols_.push_back(c);
  }
  if (cols_.empty()) throw Error("cannot write " + path_.string() + ": the log has no deterministic columns");

  file_ = std::fopen(path_.c_str(), "wb");
  if (!file_) throw WriteError("cannot open " + path_.string() + " for writing: " + std::strerror(errno));
  buf_.reserve(1 << 20);
  for (std::size_t k = 0; k < cols_.size(); ++k) {
    if (k) buf_.push_back(',');
    AppendHeaderField(&buf_, log.names()[cols_[k]]);
  }
  buf_.push_back('\n');
}

LogCsvWriter::~LogCsvWriter() {
  if (file_) std::fclose(file_);
}

void LogCsvWriter::Flush() {
  WriteChunk(file_, buf_, path_);
  bytes_ += buf_.size();
  buf_.clear();
}

void LogCsvWriter::Append(const sim::Log& log) {
  UVTRACK_CHECK(file_ != nullptr, "LogCsvWriter::Append after Close");
  std::vector<const std::vector<double>*> data;
  data.reserve(cols_.size());
  for (int c : cols_) data.push_back(&log.column(c));
  const std::size_t rows = log.rows();
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t k = 0; k < data.size(); ++k) {
      if (k) buf_.push_back(',');
      AppendCsvNumber(&buf_, (*data[k])[r]);
    }
    buf_.push_back('\n');
    if (buf_.size() > (1u << 20) - 4096) Flush();
  }
}

void LogCsvWriter::Close() {
  UVTRACK_CHECK(file_ != nullptr, "LogCsvWriter::Close twice");
  Flush();
  std::FILE* raw = file_;
  file_ = nullptr;
  if (std::fclose(raw) != 0) throw WriteError("cannot write " + path_.string() + ": " + std::strerror(errno));
}

void WriteLogCsv(const sim::Log& log, const std::filesystem::path& path) {
  LogCsvWriter w(log, path);
  w.Append(log);
  w.Close();
}

sim::Log ReadLogCsv(const std::filesystem::path& path) {
  // A log of a long run is large: allow 1 GiB (about 4e6 rows of 30 columns).
  return ParseLogCsv(ReadTextFile(path, "log CSV file", std::size_t{1} << 30), path.string());
}

sim::Log ParseLogCsv(std::string_view text, const std::string& path) {
  if (text.empty()) throw Error(path + ": empty file, expected a header row with column names");

  std::size_t pos = 0;
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) pos = 3;  // a UTF-8 byte order mark (spreadsheet exports)
  std::size_t line_no = 0;
  // Returns the next line without its terminator; false at the end of the text.
  auto next_line = [&](std::string_view* line) {
    if (pos >= text.size()) return false;
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string_view l(text.data() + pos, end - pos);
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    *line = l;
    pos = end + 1;
    ++line_no;
    return true;
  };

  std::string_view line;
  next_line(&line);
  if (line.empty()) throw Error(Where(path, 1) + "empty header row, expected column names");
  std::vector<std::string> names = ParseHeader(line, path);
  {
    std::unordered_set<std::string> seen;
    for (const auto& n : names) {
      if (!seen.insert(n).second) throw Error(Where(path, 1) + "duplicate column name '" + n + "'");
    }
  }
  const std::size_t nc = names.size();
  std::vector<std::vector<double>> columns(nc);

  while (next_line(&line)) {
    if (line.empty()) throw Error(Where(path, line_no) + "blank line");
    const char* p = line.data();
    const char* const end = line.data() + line.size();
    std::size_t k = 0;
    for (;;) {
      const char* fe = static_cast<const char*>(std::memchr(p, ',', static_cast<std::size_t>(end - p)));
      if (!fe) fe = end;
      if (k >= nc) {
        std::size_t found = nc + 1;
        for (const char* q = fe; q < end; ++q) found += (*q == ',') ? 1 : 0;
        throw Error(Where(path, line_no) + "expected " + std::to_string(nc) + " fields, found " + std::to_string(found));
      }
      if (fe == p) {
        throw Error(Where(path, line_no) + "empty field for column '" + names[k] + "' (field " + std::to_string(k + 1) +
                    ")");
      }
      double v = 0.0;
      const auto r = std::from_chars(p, fe, v);
      if (r.ec != std::errc() || r.ptr != fe) {
        std::string what = r.ec == std::errc::result_out_of_range ? "out of the range of double" : "not a number";
        throw Error(Where(path, line_no) + "column '" + names[k] + "' (field " + std::to_string(k + 1) + "): '" +
                    std::string(p, fe) + "' is " + what);
      }
      columns[k].push_back(v);
      ++k;
      if (fe == end) break;
      p = fe + 1;
    }
    if (k != nc) {
      throw Error(Where(path, line_no) + "expected " + std::to_string(nc) + " fields, found " + std::to_string(k));
    }
  }
  return sim::Log::FromColumns(std::move(names), std::move(columns));
}

}  // namespace uvtrack::output
