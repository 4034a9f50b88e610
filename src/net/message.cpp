#include "net/message.h"

#include <nats/nats.h>

#include <string>
#include <utility>

#include "net/nats_error.h"

namespace improv::net {

Message::Message(natsMsg* message, natsConnection* connection)
    : message_(message), connection_(connection) {}

Message::Message(Message&& other) noexcept
    : message_(std::exchange(other.message_, nullptr)),
      connection_(std::exchange(other.connection_, nullptr)) {}

Message& Message::operator=(Message&& other) noexcept {
  if (this != &other) {
    if (message_ != nullptr) natsMsg_Destroy(message_);
    message_ = std::exchange(other.message_, nullptr);
    connection_ = std::exchange(other.connection_, nullptr);
  }
  return *this;
}

Message::~Message() {
  if (message_ != nullptr) natsMsg_Destroy(message_);
}

std::string_view Message::subject() const {
  const char* subject = message_ != nullptr ? natsMsg_GetSubject(message_) : nullptr;
  return subject != nullptr ? subject : "";
}

std::string_view Message::reply() const {
  const char* reply = message_ != nullptr ? natsMsg_GetReply(message_) : nullptr;
  return reply != nullptr ? reply : "";
}

std::string_view Message::data() const {
  if (message_ == nullptr) return {};
  const char* data = natsMsg_GetData(message_);
  int length = natsMsg_GetDataLength(message_);
  return data != nullptr && length > 0 ? std::string_view(data, static_cast<std::size_t>(length))
                                       : std::string_view();
}

std::optional<std::string_view> Message::header(std::string_view name) const {
  if (message_ == nullptr) return std::nullopt;
  const char* value = nullptr;
  if (natsMsgHeader_Get(message_, std::string(name).c_str(), &value) != NATS_OK ||
      value == nullptr) {
    return std::nullopt;
  }
  return std::string_view(value);
}

Status Message::respond(std::string_view data) const {
  std::string reply(this->reply());
  if (reply.empty() || connection_ == nullptr) {
    return Error{ErrorKind::invalid, 0,
                 "the message on " + std::string(subject()) + " asks for no reply"};
  }
  natsStatus status = natsConnection_Publish(connection_, reply.c_str(), data.data(),
                                             static_cast<int>(data.size()));
  if (status != NATS_OK) return error_from(status, "cannot reply on " + reply);
  return {};
}

}  // namespace improv::net
