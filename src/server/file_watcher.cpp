#include "server/file_watcher.h"

#include <sys/inotify.h>
#include <unistd.h>

#include <array>
#include <boost/asio/posix/stream_descriptor.hpp>
#include <boost/asio/steady_timer.hpp>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>

namespace improv::server {
namespace {
constexpr std::uint32_t kEvents =
    IN_CLOSE_WRITE | IN_CREATE | IN_MOVED_TO | IN_MOVED_FROM | IN_DELETE | IN_ATTRIB;
}  // namespace

struct FileWatcher::Impl {
  Impl(boost::asio::io_context& io, std::function<void()> changed)
      : descriptor(io), quiet(io), changed(std::move(changed)) {
    const int fd = inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
    if (fd >= 0) descriptor.assign(fd);
  }

  void read() {
    descriptor.async_read_some(boost::asio::buffer(buffer),
                               [this](const boost::system::error_code& error, std::size_t bytes) {
                                 if (error) return;  // closed
                                 take(bytes);
                                 read();
                               });
  }

  // The events in the first `bytes` of the buffer: a change to a watched file's name in a
  // watched folder (re)starts the quiet time.
  void take(std::size_t bytes) {
    bool ours = false;
    for (std::size_t at = 0; at + sizeof(inotify_event) <= bytes;) {
      inotify_event event;
      std::memcpy(&event, buffer.data() + at, sizeof event);
      const std::size_t length = sizeof(inotify_event) + event.len;
      if (at + length > bytes) break;
      const char* name = reinterpret_cast<const char*>(buffer.data() + at + sizeof(inotify_event));
      auto folder = folders.find(event.wd);
      if ((event.mask & IN_Q_OVERFLOW) != 0) ours = true;  // some were lost: look again
      if (folder != folders.end() && event.len > 0 && folder->second.count(name) > 0) ours = true;
      at += length;
    }
    if (!ours) return;
    quiet.expires_after(kQuiet);
    quiet.async_wait([this](const boost::system::error_code& error) {
      if (!error) changed();
    });
  }

  boost::asio::posix::stream_descriptor descriptor;
  boost::asio::steady_timer quiet;
  std::function<void()> changed;
  std::map<int, std::set<std::string>> folders;  // watch → the watched names in it
  alignas(inotify_event) std::array<std::uint8_t, 16 * 1024> buffer;
  bool reading = false;
};

FileWatcher::FileWatcher(boost::asio::io_context& io, std::function<void()> changed)
    : impl_(std::make_unique<Impl>(io, std::move(changed))) {}

FileWatcher::~FileWatcher() { close(); }

bool FileWatcher::watch(const std::vector<std::string>& files, std::string* error) {
  Impl& w = *impl_;
  if (!w.descriptor.is_open()) {
    if (error) *error = std::string("inotify: ") + std::strerror(errno);
    return false;
  }
  for (const auto& [wd, names] : w.folders) inotify_rm_watch(w.descriptor.native_handle(), wd);
  w.folders.clear();
  bool all = true;
  for (const std::string& file : files) {
    const std::filesystem::path path(file);
    std::string folder = path.parent_path().string();
    if (folder.empty()) folder = ".";
    const int wd = inotify_add_watch(w.descriptor.native_handle(), folder.c_str(), kEvents);
    if (wd < 0) {
      if (error && all) *error = folder + ": " + std::strerror(errno);
      all = false;
      continue;
    }
    w.folders[wd].insert(path.filename().string());
  }
  if (!w.reading) {
    w.reading = true;
    w.read();
  }
  return all;
}

void FileWatcher::close() {
  if (!impl_) return;
  boost::system::error_code ignored;
  impl_->quiet.cancel();
  impl_->descriptor.close(ignored);
}

}  // namespace improv::server
