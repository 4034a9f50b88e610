#include "share.h"

#include <filesystem>
#include <system_error>

namespace improv::apps {

std::string web_root() {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::path self = fs::read_symlink("/proc/self/exe", error);
  if (!error) {
    const fs::path installed = self.parent_path().parent_path() / "share" / "improv" / "web";
    if (fs::is_regular_file(installed / "index.html", error)) return installed.string();
  }
  return IMPROV_WEB_ROOT;
}

}  // namespace improv::apps
