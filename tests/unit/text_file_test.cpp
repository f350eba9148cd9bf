// ReadTextFile (common/text_file.hpp): regular files only, up to a size limit.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "test_utilities/cli_runner.hpp"
#include "uvtrack/common/error.hpp"
#include "uvtrack/common/text_file.hpp"

namespace uvtrack {
namespace {

std::string Message(const std::filesystem::path& p, std::size_t max_bytes = kMaxInputFileBytes) {
  try {
    (void)ReadTextFile(p, "test file", max_bytes);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(ReadTextFile, ReadsARegularFileExactly) {
  const testing::TempDir dir("uvtrack_text_file");
  const std::string text = std::string("a: 1\r\n\0b", 8) + std::string(200000, 'x');
  std::ofstream(dir / "f.yaml", std::ios::binary) << text;
  EXPECT_EQ(ReadTextFile(dir / "f.yaml", "test file"), text);
}

TEST(ReadTextFile, RefusesDevicesFifosFoldersMissingAndLargeFiles) {
  const testing::TempDir dir("uvtrack_text_file");
  EXPECT_NE(Message("/dev/zero").find("/dev/zero: not a regular file"), std::string::npos) << Message("/dev/zero");
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
  EXPECT_NE(Message(dir / "fifo").find("not a regular file"), std::string::npos);
  EXPECT_NE(Message(dir.path()).find("is a folder"), std::string::npos);
  EXPECT_NE(Message(dir / "missing").find("o such file"), std::string::npos);
  std::ofstream(dir / "big", std::ios::binary) << std::string(3u << 20, 'x');
  EXPECT_NE(Message(dir / "big", 2u << 20).find("larger than the 2 MiB a test file may have"), std::string::npos)
      << Message(dir / "big", 2u << 20);
  EXPECT_EQ(Message(dir / "big", 4u << 20), "");
}

}  // namespace
}  // namespace uvtrack
