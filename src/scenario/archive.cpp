#include "scenario/archive.hpp"

#include <charconv>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <yaml-cpp/eventhandler.h>

#include "uvtrack/common/text_file.hpp"

namespace uvtrack::scenario {

namespace {
std::string SizeNote(const YAML::Node& n) {
  return n.IsSequence() ? " of " + std::to_string(n.size()) + " entries" : std::string();
}
bool src_is_set(const std::string& file) { return file.rfind("--set ", 0) == 0; }
}  // namespace

std::string TypeName(const YAML::Node& n) {
  if (!n.IsDefined()) return "nothing";
  switch (n.Type()) {
    case YAML::NodeType::Null: return "null";
    case YAML::NodeType::Scalar: return "the scalar '" + n.Scalar() + "'";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
    default: return "an undefined node";
  }
}

SourceLocation SourceMap::Find(const std::string& path) const {
  std::string p = path;
  while (true) {
    auto it = map_.find(p);
    if (it != map_.end()) return it->second;
    const auto dot = p.find_last_of(".[");
    if (dot == std::string::npos) break;
    p = p.substr(0, dot);
  }
  auto it = map_.find("");
  if (it != map_.end()) return it->second;
  return {};
}

std::string SourceMap::Format(const std::string& path, const std::string& message) const {
  const SourceLocation loc = Find(path);
  std::ostringstream os;
  os << (loc.file.empty() ? "<input>" : loc.file);
  if (loc.line > 0) os << ":" << loc.line << ":" << loc.column;
  const std::string shown = loc.display_prefix + path;
  os << ": " << (shown.empty() ? "(top level)" : shown) << ": " << message;
  // A --set override below this key may be the cause even when the check names a parent key.
  for (const auto& [set_path, assignment] : set_overrides_) {
    const bool below = path.empty() || set_path == path ||
                       (set_path.size() > path.size() && set_path.compare(0, path.size(), path) == 0 &&
                        (set_path[path.size()] == '.' || set_path[path.size()] == '['));
    if (below && loc.file != "--set " + assignment) os << " (value set by --set " << assignment << ")";
  }
  return os.str();
}

std::string FileAttribution::FileFor(const std::string& path) const { return Attribute(path).file; }

FileAttribution::Source FileAttribution::Attribute(const std::string& path) const {
  Source best{default_file, default_prefix};
  std::size_t best_len = 0;
  bool found = false;
  for (const auto& [prefix, src] : prefix_file) {
    const bool match = path == prefix || (path.size() > prefix.size() && path.compare(0, prefix.size(), prefix) == 0 &&
                                          (path[prefix.size()] == '.' || path[prefix.size()] == '['));
    if (match && (!found || prefix.size() >= best_len)) {
      best = src;
      best_len = prefix.size();
      found = true;
    }
  }
  return best;
}

YamlReader::YamlReader(const YAML::Node& node, std::string path, const FileAttribution* files, SourceMap* map)
    : node_(node), path_(std::move(path)), files_(files), map_(map) {}

void YamlReader::Record(const std::string& path, const YAML::Node& n) const {
  if (!map_) return;
  const YAML::Mark m = n.Mark();
  SourceLocation loc;
  if (files_) {
    const auto src = files_->Attribute(path);
    loc.file = src.file;
    loc.display_prefix = src.display_prefix;
  }
  if (!m.is_null() && !src_is_set(loc.file)) {
    loc.line = m.line + 1;
    loc.column = m.column + 1;
  }
  map_->Record(path, loc);
}

void YamlReader::Fail(const YAML::Node& at, const std::string& path, const std::string& message) const {
  const YAML::Mark m = at.Mark();
  std::ostringstream os;
  FileAttribution::Source src;
  if (files_) src = files_->Attribute(path);
  os << (src.file.empty() ? "<input>" : src.file);
  if (!m.is_null() && !src_is_set(src.file)) os << ":" << m.line + 1 << ":" << m.column + 1;
  const std::string shown = src.display_prefix + path;
  os << ": " << (shown.empty() ? "(top level)" : shown) << ": " << message;
  throw Error::Located(os.str());
}

void YamlReader::Finish() const {
  if (!node_.IsMap()) return;
  std::set<std::string> keys;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string k = it->first.Scalar();
    // Keys merged from overrides are new nodes without a position: point at the value instead.
    const YAML::Node at = it->first.Mark().is_null() ? it->second : it->first;
    if (!keys.insert(k).second) {
      const std::string kp = path_.empty() ? k : path_ + "." + k;
      Fail(at, kp, "duplicate key '" + k + "' (YAML would silently keep only one value); remove one of them");
    }
    if (seen_.count(k) == 0) {
      std::string allowed;
      for (const auto& s : seen_) allowed += (allowed.empty() ? "" : ", ") + s;
      const std::string kp = path_.empty() ? k : path_ + "." + k;
      Fail(at, kp, "unknown key '" + k + "' (allowed here: " + allowed + ")");
    }
  }
}

namespace {

bool ParseDouble(const std::string& s, double* out) {
  if (s == ".inf" || s == ".Inf" || s == "+.inf" || s == "inf") {
    *out = HUGE_VAL;
    return true;
  }
  if (s == "-.inf" || s == "-.Inf" || s == "-inf") {
    *out = -HUGE_VAL;
    return true;
  }
  const char* b = s.data();
  const char* e = b + s.size();
  if (b != e && *b == '+') ++b;
  auto [ptr, ec] = std::from_chars(b, e, *out);
  return ec == std::errc() && ptr == e;
}

}  // namespace

void YamlReader::Read(const YAML::Node& n, const std::string& p, double* v) const {
  if (!n.IsScalar() || !ParseDouble(n.Scalar(), v)) Fail(n, p, "expected a number, got " + TypeName(n));
  if (std::isnan(*v)) Fail(n, p, "NaN is not allowed");
}

void YamlReader::Read(const YAML::Node& n, const std::string& p, int* v) const {
  double d = 0.0;
  if (!n.IsScalar() || !ParseDouble(n.Scalar(), &d) || d != std::floor(d) || std::abs(d) > 2e9) {
    Fail(n, p, "expected an integer, got " + TypeName(n));
  }
  *v = static_cast<int>(d);
}

void YamlReader::Read(const YAML::Node& n, const std::string& p, std::uint64_t* v) const {
  if (!n.IsScalar()) Fail(n, p, "expected a non-negative integer, got " + TypeName(n));
  const std::string& s = n.Scalar();
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), *v);
  if (ec != std::errc() || ptr != s.data() + s.size()) Fail(n, p, "expected a non-negative integer, got " + TypeName(n));
}

void YamlReader::Read(const YAML::Node& n, const std::string& p, bool* v) const {
  if (!n.IsScalar()) Fail(n, p, "expected true or false, got " + TypeName(n));
  const std::string& s = n.Scalar();
  if (s == "true" || s == "True" || s == "yes" || s == "on") {
    *v = true;
  } else if (s == "false" || s == "False" || s == "no" || s == "off") {
    *v = false;
  } else {
    Fail(n, p, "expected true or false, got " + TypeName(n));
  }
}

void YamlReader::Read(const YAML::Node& n, const std::string& p, std::string* v) const {
  if (!n.IsScalar()) Fail(n, p, "expected a string, got " + TypeName(n));
  *v = n.Scalar();
}

void YamlReader::Read(const YAML::Node& n, const std::string& p, Vector3* v) const {
  if (!n.IsSequence() || n.size() != 3) Fail(n, p, "expected a list of 3 numbers, got " + TypeName(n) + SizeNote(n));
  for (int i = 0; i < 3; ++i) Read(n[i], p + "[" + std::to_string(i) + "]", &(*v)[i]);
}

void YamlReader::Read(const YAML::Node& n, const std::string& p, Vector6* v) const {
  if (!n.IsSequence() || n.size() != 6) Fail(n, p, "expected a list of 6 numbers, got " + TypeName(n) + SizeNote(n));
  for (int i = 0; i < 6; ++i) Read(n[i], p + "[" + std::to_string(i) + "]", &(*v)[i]);
}

void YamlReader::Read(const YAML::Node& n, const std::string& p, Range* v) const {
  if (n.IsScalar()) {
    double s = 0.0;
    Read(n, p, &s);
    if (s < 0.0) Fail(n, p, "a symmetric limit must be >= 0 (it means [-value, value]); use [min, max] otherwise");
    v->min = -s;
    v->max = s;
    return;
  }
  if (!n.IsSequence() || n.size() != 2) Fail(n, p, "expected a number or a pair [min, max], got " + TypeName(n));
  Read(n[0], p + "[0]", &v->min);
  Read(n[1], p + "[1]", &v->max);
  if (!(v->min <= v->max)) Fail(n, p, "inverted limits: min > max; write [min, max] with min <= max");
}

void YamlReader::Read(const YAML::Node& n, const std::string& p, Matrix6Spec* v) const {
  if (!n.IsSequence() || n.size() != 6) Fail(n, p, "expected a 6-list (diagonal) or a 6x6 list of lists, got " + TypeName(n));
  v->value.setZero();
  if (n[0].IsScalar()) {
    v->diagonal_form = true;
    for (int i = 0; i < 6; ++i) Read(n[i], p + "[" + std::to_string(i) + "]", &v->value(i, i));
    return;
  }
  v->diagonal_form = false;
  for (int i = 0; i < 6; ++i) {
    const std::string rp = p + "[" + std::to_string(i) + "]";
    if (!n[i].IsSequence() || n[i].size() != 6) Fail(n[i], rp, "expected a row of 6 numbers, got " + TypeName(n[i]));
    for (int j = 0; j < 6; ++j) Read(n[i][j], rp + "[" + std::to_string(j) + "]", &v->value(i, j));
  }
}

void YamlReader::Read(const YAML::Node& n, const std::string& p, Matrix3Spec* v) const {
  if (!n.IsSequence() || n.size() != 3) Fail(n, p, "expected a 3-list (diagonal) or a 3x3 list of lists, got " + TypeName(n));
  v->value.setZero();
  if (n[0].IsScalar()) {
    v->diagonal_form = true;
    for (int i = 0; i < 3; ++i) Read(n[i], p + "[" + std::to_string(i) + "]", &v->value(i, i));
    return;
  }
  v->diagonal_form = false;
  for (int i = 0; i < 3; ++i) {
    const std::string rp = p + "[" + std::to_string(i) + "]";
    if (!n[i].IsSequence() || n[i].size() != 3) Fail(n[i], rp, "expected a row of 3 numbers, got " + TypeName(n[i]));
    for (int j = 0; j < 3; ++j) Read(n[i][j], rp + "[" + std::to_string(j) + "]", &v->value(i, j));
  }
}

// ---- writer ----

YAML::Node YamlWriter::ToNode(double v) {
  if (std::isinf(v)) return YAML::Node(v > 0 ? ".inf" : "-.inf");
  char buf[32];
  // Shortest representation that round-trips.
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof(buf), v);
  (void)ec;
  return YAML::Node(std::string(buf, ptr));
}

YAML::Node YamlWriter::ToNode(const Vector3& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (int i = 0; i < 3; ++i) n.push_back(ToNode(v[i]));
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

YAML::Node YamlWriter::ToNode(const Vector6& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (int i = 0; i < 6; ++i) n.push_back(ToNode(v[i]));
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

YAML::Node YamlWriter::ToNode(const Range& v) {
  if (v.min == -v.max) return ToNode(v.max);
  YAML::Node n(YAML::NodeType::Sequence);
  n.push_back(ToNode(v.min));
  n.push_back(ToNode(v.max));
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

YAML::Node YamlWriter::ToNode(const Matrix6Spec& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  const bool diag = v.value.isDiagonal(0.0);
  for (int i = 0; i < 6; ++i) {
    if (diag) {
      n.push_back(ToNode(v.value(i, i)));
    } else {
      YAML::Node row(YAML::NodeType::Sequence);
      for (int j = 0; j < 6; ++j) row.push_back(ToNode(v.value(i, j)));
      row.SetStyle(YAML::EmitterStyle::Flow);
      n.push_back(row);
    }
  }
  if (diag) n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

YAML::Node YamlWriter::ToNode(const Matrix3Spec& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  const bool diag = v.value.isDiagonal(0.0);
  for (int i = 0; i < 3; ++i) {
    if (diag) {
      n.push_back(ToNode(v.value(i, i)));
    } else {
      YAML::Node row(YAML::NodeType::Sequence);
      for (int j = 0; j < 3; ++j) row.push_back(ToNode(v.value(i, j)));
      row.SetStyle(YAML::EmitterStyle::Flow);
      n.push_back(row);
    }
  }
  if (diag) n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

// ---- documents ----

namespace {

/// Records where each document of a YAML stream starts and where its root node is (the parser's
/// events; no nodes are built).
class DocumentStarts : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> starts, roots;
  void OnDocumentStart(const YAML::Mark& mark) override {
    starts.push_back(mark);
    roots.push_back(YAML::Mark::null_mark());
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t) override { Node(m); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { Node(m); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t, const std::string&) override { Node(m); }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    Node(m);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    Node(m);
  }
  void OnMapEnd() override {}

 private:
  void Node(const YAML::Mark& m) {
    if (!roots.empty() && roots.back().is_null()) roots.back() = m;
  }
};

std::string At(const std::string& file_label, const YAML::Mark& m) {
  std::ostringstream os;
  os << file_label;
  if (!m.is_null()) os << ":" << m.line + 1 << ":" << m.column + 1;
  return os.str();
}

}  // namespace

YAML::Node ParseYaml(const std::string& text, const std::string& file_label) {
  try {
    // Every document is looked at: a second one ('---') would otherwise be ignored without a word.
    // Not with YAML::LoadAll: yaml-cpp 0.7 loops forever (allocating) when a document starts with
    // a token its parser cannot place, e.g. a ',' outside [ ] or { } (the token is never consumed,
    // so every further "document" starts at the same place). Here at most three documents are
    // read, and a document that starts where the previous one did is that syntax error.
    std::istringstream in(text);
    YAML::Parser parser(in);
    DocumentStarts docs;
    while (docs.starts.size() < 3 && parser.HandleNextDocument(docs)) {
      const std::size_t n = docs.starts.size();
      if (n >= 2 && docs.starts[n - 1].pos == docs.starts[n - 2].pos) {
        throw Error::Located(At(file_label, docs.starts[n - 1]) +
                             ": YAML syntax error: unexpected token here (a stray ',' outside [ ] or { }?)");
      }
    }
    if (docs.starts.size() > 1) {
      throw Error::Located(At(file_label, docs.roots[1].is_null() ? docs.starts[1] : docs.roots[1]) +
                           ": a second YAML document ('---') in the file; a file holds one scenario, vehicle or "
                           "actuation: remove the second document or move it to its own file");
    }
    return docs.starts.empty() ? YAML::Node() : YAML::Load(text);
  } catch (const YAML::Exception& e) {
    std::ostringstream os;
    os << file_label;
    if (!e.mark.is_null()) os << ":" << e.mark.line + 1 << ":" << e.mark.column + 1;
    os << ": YAML syntax error: " << e.msg;
    throw Error::Located(os.str());
  }
}

YAML::Node LoadYamlFile(const std::string& path) { return ParseYaml(ReadTextFile(path, "YAML file"), path); }

namespace {

struct PathPart {
  std::string key;
  int index = -1;  // >= 0 for a list index
};

/// A list index of a key path: digits only, at most kMaxIndex (no list in a scenario is longer).
int ParseIndex(const std::string& digits, const std::string& assignment) {
  constexpr int kMaxIndex = 999999;
  int v = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
  if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos || ec != std::errc() ||
      end != digits.data() + digits.size() || v > kMaxIndex) {
    throw Error("--set " + assignment + ": list index '" + digits + "' is not a number from 0 to " +
                std::to_string(kMaxIndex));
  }
  return v;
}

/// key ( '.' key | '[' index ']' )*, keys non-empty. A key of digits only is a list index.
std::vector<PathPart> SplitPath(const std::string& path, const std::string& assignment) {
  const auto fail = [&](const std::string& why) -> void {
    throw Error("--set " + assignment + ": " + why + " (key paths look like simulation.dt or controllers[0].kp[2])");
  };
  std::vector<PathPart> parts;
  std::size_t i = 0;
  bool expect_key = true;  // at the start and after '.'
  while (i < path.size()) {
    const char c = path[i];
    if (c == '[') {
      if (parts.empty() || expect_key) fail("'[' must follow a key");
      const auto close = path.find(']', i);
      if (close == std::string::npos) fail("unbalanced '[' in key path");
      parts.push_back({"", ParseIndex(path.substr(i + 1, close - i - 1), assignment)});
      i = close + 1;
      expect_key = false;
    } else if (c == '.') {
      if (expect_key) fail(parts.empty() ? "the key path starts with '.'" : "empty key between two '.'");
      expect_key = true;
      ++i;
    } else if (c == ']') {
      fail("unbalanced ']' in key path");
    } else {
      if (!expect_key) fail("expected '.' or '[' after ']'");
      const std::size_t end = path.find_first_of(".[]", i);
      const std::string key = path.substr(i, end == std::string::npos ? std::string::npos : end - i);
      const bool numeric = key.find_first_not_of("0123456789") == std::string::npos;
      parts.push_back(numeric ? PathPart{"", ParseIndex(key, assignment)} : PathPart{key, -1});
      i += key.size();
      expect_key = false;
    }
  }
  if (expect_key) fail(parts.empty() ? "empty key path" : "the key path ends with '.'");
  return parts;
}

}  // namespace

std::string ApplySetOverride(YAML::Node* root, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw Error("--set " + assignment + ": expected dotted.key=value (e.g. simulation.dt=0.005)");
  }
  const std::string path = assignment.substr(0, eq);
  const std::string value_text = assignment.substr(eq + 1);
  const auto parts = SplitPath(path, assignment);
  if (value_text.empty()) {
    throw Error("--set " + assignment + ": no value after '='; give one (e.g. " + path +
                "=0.005), or leave the --set out to keep the file's value");
  }
  YAML::Node value;
  try {
    value = YAML::Load(value_text);
  } catch (const YAML::Exception& e) {
    throw Error("--set " + assignment + ": value is not valid YAML: " + e.msg);
  }
  if (!value_text.empty() && value.IsNull()) value = YAML::Node(value_text);
  // Walk with node references; yaml-cpp nodes are handles, so assignment writes through.
  std::vector<YAML::Node> chain{*root};
  std::string done;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node cur = chain.back();
    const PathPart& part = parts[i];
    done += (part.index >= 0 ? "[" + std::to_string(part.index) + "]" : (done.empty() ? "" : ".") + part.key);
    if (part.index >= 0) {
      if (!cur.IsSequence() || part.index >= static_cast<int>(cur.size())) {
        throw Error("--set " + assignment + ": '" + done + "' is not an existing list element");
      }
      chain.push_back(cur[part.index]);
    } else {
      if (cur.IsDefined() && !cur.IsNull() && !cur.IsMap()) {
        throw Error("--set " + assignment + ": '" + done + "' cannot hold keys (it is not a mapping)");
      }
      YAML::Node next = cur[part.key];
      if (!next.IsDefined() || next.IsNull()) {
        cur[part.key] = YAML::Node(YAML::NodeType::Map);
        next = cur[part.key];
      }
      chain.push_back(next);
    }
  }
  YAML::Node parent = chain.back();
  const PathPart& last = parts.back();
  if (last.index >= 0) {
    if (!parent.IsSequence() || last.index >= static_cast<int>(parent.size())) {
      throw Error("--set " + assignment + ": list index " + std::to_string(last.index) + " does not exist");
    }
    parent[last.index] = value;
  } else {
    if (parent.IsDefined() && !parent.IsNull() && !parent.IsMap()) {
      throw Error("--set " + assignment + ": the parent of '" + last.key + "' is not a mapping");
    }
    parent[last.key] = value;
  }
  std::string dotted;
  for (const auto& p : parts) {
    dotted += p.index >= 0 ? "[" + std::to_string(p.index) + "]" : (dotted.empty() ? "" : ".") + p.key;
  }
  return dotted;
}

void DeepMerge(YAML::Node* base, const YAML::Node& overrides, const std::string& prefix,
               std::vector<std::string>* paths) {
  if (!overrides.IsMap() || !base->IsMap()) {
    *base = overrides;  // shared, not cloned: keeps the override's line numbers
    if (paths) paths->push_back(prefix);
    return;
  }
  for (auto it = overrides.begin(); it != overrides.end(); ++it) {
    const std::string k = it->first.Scalar();
    const std::string kp = prefix.empty() ? k : prefix + "." + k;
    YAML::Node child = (*base)[k];
    if (child.IsDefined() && child.IsMap() && it->second.IsMap()) {
      DeepMerge(&child, it->second, kp, paths);
    } else {
      (*base)[k] = it->second;  // shared, keeps marks
      if (paths) paths->push_back(kp);
    }
  }
}

std::string EmitYaml(const YAML::Node& n) {
  YAML::Emitter e;
  e.SetIndent(2);
  e << n;
  return std::string(e.c_str()) + "\n";
}

int DofFromName(const std::string& name) {
  for (int i = 0; i < 6; ++i) {
    if (name == kDofNames[i]) return i;
  }
  return -1;
}

int NuIndexFromSymbol(const std::string& s) {
  for (int i = 0; i < 6; ++i) {
    if (s == kNuNames[i]) return i;
  }
  return -1;
}

}  // namespace uvtrack::scenario
