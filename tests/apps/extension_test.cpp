// The example of extending the language from C++ (examples/extending/): scripts use a native
// signal, condition and command by name.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace {

std::string run(const std::string& arguments, int* exit_code) {
  std::string command = std::string(IMPROV_EXTENSION_EXAMPLE) + " " + arguments + " 2>&1";
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return out;
  std::array<char, 4096> buffer;
  while (std::size_t n = fread(buffer.data(), 1, buffer.size(), pipe)) out.append(buffer.data(), n);
  int status = pclose(pipe);
  *exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

TEST(Extensions, ScriptsUseNativeCommandsConditionsAndSignalsByName) {
  int exit_code = -1;
  std::string trace =
      run(std::string(IMPROV_SOURCE_DIR) + "/examples/extending/heartbeat.improv 12", &exit_code);
  ASSERT_EQ(exit_code, 0) << trace;
  // The native condition holds from t = 8; the native command then counts and stretches.
  EXPECT_NE(
      trace.find(
          "\"event\":\"property.set\",\"owner\":\"Sam\",\"property\":\"stretches\",\"value\":1"),
      std::string::npos)
      << trace;
  EXPECT_NE(trace.find("\"t\":8.016666666666667,\"actor\":\"Sam\",\"event\":\"action.select\","
                       "\"group\":\"Chest\",\"action\":\"Stretch\""),
            std::string::npos)
      << trace;
}

TEST(Extensions, WithoutTheProgramTheNamesAreUnknown) {
  std::string command = std::string(IMPROV_BINARY) + " check " + IMPROV_SOURCE_DIR +
                        "/examples/extending/heartbeat.improv 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string out;
  std::array<char, 4096> buffer;
  while (std::size_t n = fread(buffer.data(), 1, buffer.size(), pipe)) out.append(buffer.data(), n);
  pclose(pipe);
  EXPECT_NE(out.find("unknown function heartbeat"), std::string::npos) << out;
}

}  // namespace
