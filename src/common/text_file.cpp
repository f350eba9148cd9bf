// ReadTextFile (common/text_file.hpp).
#include "uvtrack/common/text_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <system_error>

#include "uvtrack/common/error.hpp"

namespace uvtrack {

namespace fs = std::filesystem;

std::string ReadTextFile(const fs::path& path, const std::string& what, std::size_t max_bytes) {
  const std::string name = path.string();
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) {
    throw Error(name + ": cannot open " + what + (ec ? ": " + ec.message() : std::string(": no such file")));
  }
  if (fs::is_directory(st)) throw Error(name + ": is a folder, not a " + what);
  if (!fs::is_regular_file(st)) {
    throw Error(name + ": not a regular file (a device, FIFO or socket); give a " + what + " on disk");
  }
  const auto size = fs::file_size(path, ec);
  if (!ec && size > max_bytes) {
    throw Error(name + ": " + std::to_string(size) + " bytes, larger than the " + std::to_string(max_bytes >> 20) +
                " MiB a " + what + " may have");
  }
  struct Closer {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  std::unique_ptr<std::FILE, Closer> f(std::fopen(name.c_str(), "rb"));
  if (!f) throw Error(name + ": cannot open " + what + ": " + std::strerror(errno));
  std::string text;
  char chunk[1 << 16];
  for (;;) {
    const std::size_t n = std::fread(chunk, 1, sizeof chunk, f.get());
    text.append(chunk, n);
    if (text.size() > max_bytes) {  // grew while being read
      throw Error(name + ": larger than the " + std::to_string(max_bytes >> 20) + " MiB a " + what + " may have");
    }
    if (n < sizeof chunk) {
      if (std::ferror(f.get())) throw Error(name + ": cannot read " + what + ": " + std::strerror(errno));
      break;
    }
  }
  return text;
}

}  // namespace uvtrack
