#pragma once
// Watches files for changes (Linux inotify), on a live stage's io_context, so that `improv
// serve` reloads a scene when one of its files is saved (docs/ARCHITECTURE.md, "Live reload").
// It watches each file's folder, not the file: editors save by writing a new file and renaming
// it over the old one, which a watch on the old file would not see. Changes that come close
// together (an editor's write, rename and chmod) are told once, after a quiet moment.

// Boost 1.74's asio uses std::exchange without including <utility> under C++20.
#include <utility>
// clang-format off
#include <boost/asio/io_context.hpp>
// clang-format on
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace improv::server {

class FileWatcher {
 public:
  static constexpr std::chrono::milliseconds kQuiet{150};

  // Watches nothing yet; `changed` runs on `io`'s thread after some watched file changed (was
  // written, created, renamed onto, or removed).
  FileWatcher(boost::asio::io_context& io, std::function<void()> changed);
  ~FileWatcher();
  FileWatcher(const FileWatcher&) = delete;
  FileWatcher& operator=(const FileWatcher&) = delete;

  // Watches exactly `files` from now on (paths as the loader read them); false, with the reason
  // in `error`, when inotify cannot watch one's folder (the rest are watched).
  bool watch(const std::vector<std::string>& files, std::string* error);
  // Stops watching (before the io_context stops).
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace improv::server
