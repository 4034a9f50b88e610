#include "net/connection.h"

#include <nats/nats.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>

#include "net/connection_state.h"
#include "net/nats_error.h"

namespace improv::net {

std::uint64_t ConnectionState::error_count() const {
  std::lock_guard lock(mutex);
  return async_error_count;
}

std::optional<Error> ConnectionState::publish_refused_since(std::uint64_t since,
                                                            std::string_view subject) const {
  {
    std::lock_guard lock(mutex);
    for (const auto& [number, error] : async_errors) {
      if (number > since && error.kind == ErrorKind::not_permitted &&
          refuses_publish(error.text, subject)) {
        return error;
      }
    }
  }
  // nats.c keeps only the latest refusal as the connection's error; when it names this subject
  // the server refuses it to this user now (permissions do not change while connected).
  const char* text = nullptr;
  if (natsConnection_GetLastError(connection, &text) == NATS_NOT_PERMITTED && text != nullptr &&
      refuses_publish(text, subject)) {
    return Error{ErrorKind::not_permitted, NATS_NOT_PERMITTED, text};
  }
  return std::nullopt;
}

Status ConnectionState::ensure_responses() {
  std::lock_guard guard(responses_mutex);
  if (responses != nullptr) return {};
  natsInbox* inbox = nullptr;
  natsStatus status = natsInbox_Create(&inbox);
  if (status != NATS_OK) return error_from(status, "cannot make an inbox");
  inbox_prefix = std::string(inbox) + ".";
  natsInbox_Destroy(inbox);
  auto subscribed = subscribe_state(connection, inbox_prefix + "*", [this](Message reply) {
    std::string_view token_text = reply.subject().substr(inbox_prefix.size());
    std::uint64_t token = 0;
    auto [end, failed] =
        std::from_chars(token_text.data(), token_text.data() + token_text.size(), token);
    if (failed != std::errc() || end != token_text.data() + token_text.size()) return;
    bool nobody = natsMsg_IsNoResponders(reply.message_);
    {
      std::lock_guard lock(mutex);
      auto found = pending.find(token);
      if (found == pending.end() || found->second->outcome) return;
      Pending& request = *found->second;
      if (nobody) {
        request.outcome = Error{ErrorKind::no_responders, NATS_NO_RESPONDERS,
                                "no one subscribes to " + request.subject};
      } else {
        request.outcome = std::string(reply.data());
      }
    }
    changed.notify_all();
  });
  if (!subscribed) return subscribed.error();
  responses = std::move(subscribed.value());
  return {};
}

Result<std::string> ConnectionState::request(std::string_view subject, const Headers& headers,
                                             std::string_view data,
                                             std::chrono::milliseconds timeout) {
  if (Status ready = ensure_responses(); !ready) return ready.error();
  ConnectionState::Pending request{std::string(subject), std::nullopt};
  std::uint64_t token = 0;
  std::uint64_t since = 0;
  {
    std::lock_guard lock(mutex);
    token = ++next_token;
    since = async_error_count;
    pending[token] = &request;
  }
  std::string reply = inbox_prefix + std::to_string(token);
  natsMsg* message = nullptr;
  natsStatus status = natsMsg_Create(&message, request.subject.c_str(), reply.c_str(), data.data(),
                                     static_cast<int>(data.size()));
  for (const auto& [name, value] : headers) {
    if (status == NATS_OK) status = natsMsgHeader_Set(message, name.c_str(), value.c_str());
  }
  if (status == NATS_OK) status = natsConnection_PublishMsg(connection, message);
  natsMsg_Destroy(message);
  std::optional<Error> failed;
  if (status != NATS_OK) failed = error_from(status, "cannot send a request to " + request.subject);
  {
    std::unique_lock lock(mutex);
    if (!failed) changed.wait_for(lock, timeout, [&] { return request.outcome.has_value(); });
    pending.erase(token);
  }
  if (failed) return *failed;
  if (request.outcome) return std::move(*request.outcome);
  if (auto refused = publish_refused_since(since, request.subject)) return *refused;
  return Error{
      ErrorKind::timeout, NATS_TIMEOUT,
      "no reply to " + request.subject + " within " + std::to_string(timeout.count()) + " ms"};
}

bool ConnectionState::close() {
  closing = true;
  bool clean = true;
  if (responses != nullptr && !responses->stop()) {
    clean = false;
    (void)responses.release();
  }
  natsConnection_Close(connection);
  {
    std::unique_lock lock(mutex);
    if (!changed.wait_for(lock, kLastCallbackWait, [&] { return closed; })) clean = false;
  }
  natsConnection_Destroy(connection);
  connection = nullptr;
  return clean;
}

namespace {

// Ends every waiting request with `error` (the caller holds the state's mutex).
void fail_pending(ConnectionState& state, const Error& error) {
  for (auto& [token, request] : state.pending) {
    if (!request->outcome) request->outcome = error;
  }
}

}  // namespace

void ConnectionState::on_error(natsConnection* connection, natsSubscription*, natsStatus status,
                               void* closure) {
  auto* state = static_cast<ConnectionState*>(closure);
  const char* text = nullptr;
  natsStatus last = natsConnection_GetLastError(connection, &text);
  Error error{kind_of(status), static_cast<int>(status),
              last == status && text != nullptr && *text != '\0' ? std::string(text)
                                                                 : natsStatus_GetText(status)};
  {
    std::lock_guard lock(state->mutex);
    state->async_errors.emplace_back(++state->async_error_count, error);
    if (state->async_errors.size() > kKeptErrors) state->async_errors.pop_front();
    if (status == NATS_NOT_PERMITTED) {
      bool replies_refused = !state->inbox_prefix.empty() &&
                             error.text.find("Subscription") != std::string::npos &&
                             error.text.find(state->inbox_prefix) != std::string::npos;
      for (auto& [token, request] : state->pending) {
        if (!request->outcome &&
            (replies_refused || refuses_publish(error.text, request->subject))) {
          request->outcome = error;
        }
      }
    }
  }
  state->changed.notify_all();
  if (!state->closing && state->options.on_error) state->options.on_error(error);
}

void ConnectionState::on_disconnected(natsConnection*, void* closure) {
  auto* state = static_cast<ConnectionState*>(closure);
  {
    std::lock_guard lock(state->mutex);
    fail_pending(*state, Error{ErrorKind::connection, NATS_CONNECTION_DISCONNECTED,
                               "disconnected from the server while waiting for a reply"});
  }
  state->changed.notify_all();
  if (!state->closing && state->options.on_disconnected) state->options.on_disconnected();
}

void ConnectionState::on_reconnected(natsConnection*, void* closure) {
  auto* state = static_cast<ConnectionState*>(closure);
  if (!state->closing && state->options.on_reconnected) state->options.on_reconnected();
}

void ConnectionState::on_connected(natsConnection*, void* closure) {
  auto* state = static_cast<ConnectionState*>(closure);
  if (!state->closing && state->options.on_connected) state->options.on_connected();
}

void ConnectionState::on_closed(natsConnection*, void* closure) {
  auto* state = static_cast<ConnectionState*>(closure);
  bool user = !state->closing && state->options.on_closed;
  {
    std::lock_guard lock(state->mutex);
    fail_pending(*state, Error{ErrorKind::connection, NATS_CONNECTION_CLOSED,
                               "the connection closed while waiting for a reply"});
  }
  // The user's callback first: once `closed` is set the state may be freed.
  if (user) state->options.on_closed();
  std::lock_guard lock(state->mutex);
  state->closed = true;
  state->changed.notify_all();
}

int64_t ConnectionState::reconnect_delay(natsConnection*, int attempts, void* closure) {
  auto* state = static_cast<ConnectionState*>(closure);
  std::int64_t wait = state->options.backoff(attempts).count();
  std::uniform_int_distribution<std::int64_t> jitter(0, wait / 10);
  return wait + jitter(state->jitter);
}

// --- Connection ------------------------------------------------------------------------------

namespace {

struct OptionsDeleter {
  void operator()(natsOptions* options) const { natsOptions_Destroy(options); }
};

// Applies `credentials` to `options`.
natsStatus set_credentials(natsOptions* options, const Credentials& credentials) {
  return std::visit(
      [&](const auto& kind) -> natsStatus {
        using Kind = std::decay_t<decltype(kind)>;
        if constexpr (std::is_same_v<Kind, UserPassword>) {
          return natsOptions_SetUserInfo(options, kind.user.c_str(), kind.password.c_str());
        } else if constexpr (std::is_same_v<Kind, Token>) {
          return natsOptions_SetToken(options, kind.token.c_str());
        } else if constexpr (std::is_same_v<Kind, CredentialsFile>) {
          return natsOptions_SetUserCredentialsFromFiles(options, kind.path.c_str(), nullptr);
        } else {
          return NATS_OK;
        }
      },
      credentials);
}

// An error naming `what` (`file`) when that file cannot be opened for reading.
std::optional<Error> unreadable(const char* what, const std::string& file) {
  std::ifstream in(file);
  if (in) return std::nullopt;
  return Error{ErrorKind::invalid, 0,
               std::string(what) + " " + file + ": cannot read it: " + std::strerror(errno)};
}

// A file nats.c refused (not PEM, a key that is not the certificate's): a bad argument.
Error not_tls(Error error) {
  error.kind = ErrorKind::invalid;
  return error;
}

// Applies `tls` to `options` (with `secure`: TLS for certain); an error, before any connection,
// when a file cannot be read or is not what it should be.
Status set_tls(natsOptions* options, const Tls& tls, bool secure) {
  if (tls.cert_file.empty() != tls.key_file.empty()) {
    return Error{ErrorKind::invalid, 0,
                 "a client certificate needs its key, and a key its certificate"};
  }
  if (!tls.ca_file.empty()) {
    if (auto error = unreadable("the CA file", tls.ca_file)) return *error;
    natsStatus status = natsOptions_LoadCATrustedCertificates(options, tls.ca_file.c_str());
    if (status != NATS_OK) return not_tls(error_from(status, "the CA file " + tls.ca_file));
  }
  if (!tls.cert_file.empty()) {
    if (auto error = unreadable("the certificate file", tls.cert_file)) return *error;
    if (auto error = unreadable("the key file", tls.key_file)) return *error;
    natsStatus status =
        natsOptions_LoadCertificatesChain(options, tls.cert_file.c_str(), tls.key_file.c_str());
    if (status != NATS_OK) {
      return not_tls(
          error_from(status, "the certificate " + tls.cert_file + " and key " + tls.key_file));
    }
  }
  if (secure) {
    natsStatus status = natsOptions_SetSecure(options, true);
    if (status != NATS_OK) return error_from(status, "cannot ask for TLS");
  }
  return {};
}

}  // namespace

bool wants_tls(std::string_view url) {
  while (!url.empty()) {
    std::size_t comma = url.find(',');
    std::string_view one = url.substr(0, comma);
    while (!one.empty() && one.front() == ' ') one.remove_prefix(1);
    constexpr std::string_view kScheme = "tls://";
    if (one.size() >= kScheme.size()) {
      bool same = true;
      for (std::size_t i = 0; i < kScheme.size(); ++i) {
        char c = one[i];
        if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
        same = same && c == kScheme[i];
      }
      if (same) return true;
    }
    url = comma == std::string_view::npos ? std::string_view() : url.substr(comma + 1);
  }
  return false;
}

Result<Connection> Connection::connect(ConnectOptions options) {
  auto state = std::make_unique<ConnectionState>();
  state->options = std::move(options);
  const ConnectOptions& o = state->options;
  void* closure = state.get();

  natsOptions* raw = nullptr;
  natsStatus status = natsOptions_Create(&raw);
  if (status != NATS_OK) return error_from(status, "cannot make connection options");
  std::unique_ptr<natsOptions, OptionsDeleter> nats_options(raw);
  natsOptions* n = nats_options.get();
  auto step = [&](natsStatus s) {
    if (status == NATS_OK) status = s;
  };
  step(natsOptions_SetURL(n, o.url.c_str()));
  if (!o.name.empty()) step(natsOptions_SetName(n, o.name.c_str()));
  step(set_credentials(n, o.credentials));
  if (status != NATS_OK) return error_from(status, "bad connection options for " + o.url);
  const bool secure = wants_tls(o.url) || !o.tls.ca_file.empty() || !o.tls.cert_file.empty();
  if (Status tls = set_tls(n, o.tls, secure); !tls) return tls.error();
  step(natsOptions_SetTimeout(n, o.connect_timeout.count()));
  step(natsOptions_SetAllowReconnect(n, true));
  step(natsOptions_SetMaxReconnect(n, o.max_reconnects < 0 ? -1 : o.max_reconnects));
  step(natsOptions_SetCustomReconnectDelay(n, ConnectionState::reconnect_delay, closure));
  step(natsOptions_SetRetryOnFailedConnect(
      n, o.retry_on_failed_connect,
      o.retry_on_failed_connect ? ConnectionState::on_connected : nullptr, closure));
  step(natsOptions_SetSendAsap(n, true));
  step(natsOptions_SetErrorHandler(n, ConnectionState::on_error, closure));
  step(natsOptions_SetDisconnectedCB(n, ConnectionState::on_disconnected, closure));
  step(natsOptions_SetReconnectedCB(n, ConnectionState::on_reconnected, closure));
  step(natsOptions_SetClosedCB(n, ConnectionState::on_closed, closure));
  if (status != NATS_OK) return error_from(status, "bad connection options for " + o.url);

  status = natsConnection_Connect(&state->connection, n);
  if (status == NATS_NOT_YET_CONNECTED && o.retry_on_failed_connect) status = NATS_OK;
  if (status != NATS_OK) return error_from(status, "cannot connect to " + o.url);
  return Connection(std::move(state));
}

Connection::Connection(std::unique_ptr<ConnectionState> state) : state_(std::move(state)) {}
Connection::Connection(Connection&&) noexcept = default;

Connection& Connection::operator=(Connection&& other) noexcept {
  if (this != &other) {
    if (state_ != nullptr && !state_->close()) (void)state_.release();
    state_ = std::move(other.state_);
  }
  return *this;
}

Connection::~Connection() {
  if (state_ != nullptr && !state_->close()) (void)state_.release();
}

Status Connection::publish(std::string_view subject, std::string_view data) {
  std::string name(subject);
  natsStatus status = natsConnection_Publish(state_->connection, name.c_str(), data.data(),
                                             static_cast<int>(data.size()));
  if (status != NATS_OK) return error_from(status, "cannot publish to " + name);
  return {};
}

Status Connection::publish_confirmed(std::string_view subject, std::string_view data,
                                     std::chrono::milliseconds timeout) {
  std::uint64_t since = state_->error_count();
  if (Status published = publish(subject, data); !published) return published;
  if (Status flushed = flush(timeout); !flushed) return flushed;
  if (auto refused = state_->publish_refused_since(since, subject)) return *refused;
  return {};
}

Result<std::string> Connection::request(std::string_view subject, std::string_view data,
                                        std::chrono::milliseconds timeout) {
  return state_->request(subject, {}, data, timeout);
}

Result<Subscription> Connection::subscribe(std::string_view subject, MessageHandler handler) {
  auto subscribed = subscribe_state(state_->connection, subject, std::move(handler));
  if (!subscribed) return subscribed.error();
  return Subscription(std::move(subscribed.value()));
}

Status Connection::flush(std::chrono::milliseconds timeout) {
  natsStatus status = natsConnection_FlushTimeout(state_->connection, timeout.count());
  if (status != NATS_OK) return error_from(status, "flush");
  return {};
}

bool Connection::connected() const {
  return natsConnection_Status(state_->connection) == NATS_CONN_STATUS_CONNECTED;
}

std::string Connection::connected_url() const {
  char url[512] = {};
  if (natsConnection_GetConnectedUrl(state_->connection, url, sizeof url) != NATS_OK) return {};
  return url;
}

std::optional<Error> Connection::last_async_error() const {
  std::lock_guard lock(state_->mutex);
  if (state_->async_errors.empty()) return std::nullopt;
  return state_->async_errors.back().second;
}

}  // namespace improv::net
