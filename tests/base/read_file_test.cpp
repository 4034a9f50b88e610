#include "base/read_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace improv {
namespace {

namespace fs = std::filesystem;

fs::path scratch() {
  fs::path dir = fs::temp_directory_path() / "improv-read-file-test";
  fs::create_directories(dir);
  return dir;
}

std::string error_of(const std::string& path) {
  Diagnostics diagnostics;
  EXPECT_FALSE(read_file(path, {}, diagnostics).has_value());
  EXPECT_EQ(diagnostics.error_count(), 1);
  return diagnostics.all().empty() ? "" : diagnostics.all()[0].message;
}

TEST(ReadFile, ReadsARegularFileWhole) {
  fs::path path = scratch() / "scene.improv";
  std::ofstream(path, std::ios::binary) << std::string("define\0ACTOR", 12);
  Diagnostics diagnostics;
  auto text = read_file(path.string(), {}, diagnostics);
  ASSERT_TRUE(text);
  EXPECT_EQ(*text, std::string("define\0ACTOR", 12));
  EXPECT_FALSE(diagnostics.has_errors());
}

TEST(ReadFile, AMissingFileIsAnErrorNamingIt) {
  EXPECT_EQ(error_of("/nonexistent/x.improv"), "cannot read /nonexistent/x.improv: no such file");
}

TEST(ReadFile, AFolderIsAnError) {
  EXPECT_EQ(error_of("/tmp"), "cannot read /tmp: it is a folder");
}

TEST(ReadFile, ADeviceOrAPipeIsNotReadAtAll) {
  EXPECT_EQ(error_of("/dev/zero"), "cannot read /dev/zero: it is not a regular file");
  fs::path fifo = scratch() / "fifo";
  fs::remove(fifo);
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(error_of(fifo.string()), "cannot read " + fifo.string() + ": it is not a regular file");
}

TEST(ReadFile, AFileLargerThanTheLimitIsAnError) {
  fs::path path = scratch() / "big.improv";
  std::ofstream(path).close();
  fs::resize_file(path, kMaxFileBytes + 1);  // sparse: no disk used
  EXPECT_EQ(error_of(path.string()), "cannot read " + path.string() + ": it is larger than 16 MiB");
  fs::resize_file(path, kMaxFileBytes);
  Diagnostics diagnostics;
  auto text = read_file(path.string(), {}, diagnostics);
  ASSERT_TRUE(text);
  EXPECT_EQ(text->size(), kMaxFileBytes);
  fs::remove(path);
}

TEST(ReadFile, TheErrorIsAtTheGivenPosition) {
  Diagnostics diagnostics;
  read_file("/nonexistent", {3, 4, 5}, diagnostics);
  ASSERT_EQ(diagnostics.all().size(), 1u);
  EXPECT_EQ(diagnostics.all()[0].pos.file, 3u);
  EXPECT_EQ(diagnostics.all()[0].pos.line, 4u);
  EXPECT_EQ(diagnostics.all()[0].pos.column, 5u);
}

}  // namespace
}  // namespace improv
