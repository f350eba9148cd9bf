// The three error channels (design guide §5):
//  1. uvtrack::Error for misuse and bad configuration (thrown; only the CLI and tests catch it);
//  2. run outcomes as values (sim::RunStatus), never exceptions;
//  3. UVTRACK_CHECK for internal invariants (always on) and UVTRACK_DASSERT (debug only).
#pragma once

#include <stdexcept>
#include <string>

namespace uvtrack {

/// The one project exception type. `what()` is a complete, user-facing message.
///
/// Two optional facts travel with it so that the configuration layer can point at the right line
/// without inspecting the text: `key()`, a key path relative to the object that was being built
/// (e.g. "epsilon" or "terms[2].dof", set by library code that validates a parameter struct), and
/// `located()`, true when the message already starts with "file:line:col: key.path:" (set by the
/// scenario layer's SourceMap and YAML reader).
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message), message_(message) {}
  /// An error about one parameter: what() is "key: message", message() is `message`.
  static Error ForKey(const std::string& key, const std::string& message) {
    Error e(key.empty() ? message : key + ": " + message);
    e.key_ = key;
    e.message_ = message;
    return e;
  }
  /// An error whose message already names its file, line and key path.
  static Error Located(const std::string& message) {
    Error e(message);
    e.located_ = true;
    return e;
  }
  const std::string& key() const { return key_; }
  /// The message without the key prefix (equals what() when key() is empty).
  const std::string& message() const { return message_; }
  bool located() const { return located_; }

 private:
  std::string key_;
  std::string message_;
  bool located_ = false;
};

/// A result file could not be written completely (disk full, no permission, an image left
/// truncated). Never downgraded to a warning: the command fails and its staging folder is removed
/// (docs/outputs.md, "Output integrity").
class WriteError : public Error {
 public:
  using Error::Error;
};

namespace internal {
[[noreturn]] void CheckFailed(const char* condition, const char* file, int line, const std::string& msg);
}  // namespace internal

}  // namespace uvtrack

#define UVTRACK_CHECK(cond, msg)                                                  \
  do {                                                                            \
    if (!(cond)) ::uvtrack::internal::CheckFailed(#cond, __FILE__, __LINE__, msg); \
  } while (0)

#ifdef NDEBUG
#define UVTRACK_DASSERT(cond) ((void)0)
#else
#define UVTRACK_DASSERT(cond) UVTRACK_CHECK(cond, "debug assertion")
#endif
