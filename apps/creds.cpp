#include "creds.h"

#include <crypt.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <optional>

#include "io/motion_files.h"
#include "lang/loader.h"
#include "net/permissions.h"
#include "net/stage_keys.h"
#include "report.h"

namespace improv::apps {
namespace {

// bcrypt's cost: 2^10 rounds, some 50 ms of the server's time at each connection.
constexpr unsigned long kBcryptCost = 10;

// A new password: 24 random bytes from the kernel, as 48 hexadecimal digits.
std::optional<std::string> new_password() {
  unsigned char bytes[24];
  std::size_t have = 0;
  while (have < sizeof bytes) {
    ssize_t got = getrandom(bytes + have, sizeof bytes - have, 0);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) return std::nullopt;
    have += static_cast<std::size_t>(got);
  }
  std::string out;
  for (unsigned char b : bytes) out += fmt::format("{:02x}", b);
  return out;
}

// The bcrypt hash of `password` ("$2b$10$…"), which nats-server checks a password against.
std::optional<std::string> bcrypt(const std::string& password) {
  char setting[CRYPT_GENSALT_OUTPUT_SIZE];
  if (crypt_gensalt_rn("$2b$", kBcryptCost, nullptr, 0, setting, sizeof setting) == nullptr) {
    return std::nullopt;
  }
  crypt_data data{};
  const char* hash = crypt_rn(password.c_str(), setting, &data, sizeof data);
  if (hash == nullptr || hash[0] != '$') return std::nullopt;
  return std::string(hash);
}

// Writes `text` to `path`, readable and writable by its owner only, whatever mode it had.
bool write_private(const std::filesystem::path& path, const std::string& text) {
  int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0600);
  bool ok = fd >= 0 && ::fchmod(fd, 0600) == 0;
  for (std::size_t done = 0; ok && done < text.size();) {
    ssize_t wrote = ::write(fd, text.data() + done, text.size() - done);
    if (wrote < 0 && errno == EINTR) continue;
    ok = wrote > 0;
    if (ok) done += static_cast<std::size_t>(wrote);
  }
  int error = ok ? 0 : errno;
  if (fd >= 0 && ::close(fd) != 0 && ok) ok = false, error = errno;
  if (!ok) fmt::print(stderr, "error: cannot write {}: {}\n", path.string(), std::strerror(error));
  return ok;
}

// "NAME=ACTOR,ACTOR" as a mind node's grant.
std::optional<net::MindGrant> mind_grant(const std::string& text) {
  std::size_t equals = text.find('=');
  if (equals == std::string::npos) return std::nullopt;
  net::MindGrant grant{text.substr(0, equals), {}};
  std::string_view actors = std::string_view(text).substr(equals + 1);
  while (!actors.empty()) {
    std::size_t comma = actors.find(',');
    grant.actors.emplace_back(actors.substr(0, comma));
    actors = comma == std::string_view::npos ? std::string_view() : actors.substr(comma + 1);
  }
  return grant;
}

}  // namespace

int creds(const CredsOptions& options) {
  const std::string stage = net::subject_token(options.stage);  // as `improv serve` names it
  SourceSet sources;
  Diagnostics diagnostics;
  improv::io::MotionFiles motion(sources);
  auto scene = lang::load_scene(options.files, sources, diagnostics, nullptr, &motion);
  if (report(diagnostics, sources, options.max_errors) || !scene) return 1;
  std::vector<std::string> actors;
  for (const auto& actor : scene->actors) actors.push_back(scene->names.text(actor.name));
  net::Grants grants;
  grants.players = options.players;
  grants.domain = options.domain;
  for (const std::string& text : options.minds) {
    auto grant = mind_grant(text);
    if (!grant) {
      fmt::print(stderr, "error: --mind-node {}: give NAME=ACTOR,ACTOR,...\n", text);
      return 1;
    }
    grants.minds.push_back(std::move(*grant));
  }
  auto users = net::stage_users(stage, actors, grants);
  if (!users) {
    fmt::print(stderr, "error: {}\n", users.error().text);
    return 1;
  }
  std::vector<std::string> passwords, hashes;
  for (std::size_t i = 0; i < users->size(); ++i) {
    auto password = new_password();
    auto hash = password ? bcrypt(*password) : std::nullopt;
    if (!hash) {
      fmt::print(stderr, "error: cannot make a password: {}\n", std::strerror(errno));
      return 1;
    }
    passwords.push_back(std::move(*password));
    hashes.push_back(std::move(*hash));
  }
  const std::filesystem::path folder(options.out);
  std::error_code error;
  if (!std::filesystem::is_directory(folder, error)) {
    if (::mkdir(folder.c_str(), 0700) != 0) {
      fmt::print(stderr, "error: cannot make the folder {}: {}\n", options.out,
                 std::strerror(errno));
      return 1;
    }
  }
  const std::filesystem::path account = folder / (stage + ".accounts.conf");
  if (!write_private(account, net::account_config(stage, *users, hashes))) return 1;
  fmt::print("{}: the account {} for nats-server (docs/DEPLOY.md)\n", account.string(),
             net::account_name(stage));
  for (std::size_t i = 0; i < users->size(); ++i) {
    const net::StageUser& user = (*users)[i];
    const std::filesystem::path file = folder / (stage + "." + user.role_name + ".creds");
    if (!write_private(file, net::credentials_text(stage, user, passwords[i]))) return 1;
    fmt::print("{}: {}\n", file.string(), user.user);
  }
  return 0;
}

}  // namespace improv::apps
