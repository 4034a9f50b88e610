#include "net/outbox.h"

#include "base/overloaded.h"

namespace improv::net {

Outbox::Outbox(Connection& connection, KeyValue& bucket, std::size_t capacity)
    : connection_(connection), bucket_(bucket), capacity_(capacity), writer_([this] { write(); }) {}

Outbox::~Outbox() {
  if (!drain(kFinalDrain)) abandon_ = true;
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  writer_.join();
}

void Outbox::send(std::vector<Item>& batch) {
  if (batch.empty()) return;
  {
    std::lock_guard lock(mutex_);
    for (Item& item : batch) {
      if (waiting_.size() >= capacity_) {
        ++dropped_;
        continue;
      }
      waiting_.push_back(std::move(item));
    }
  }
  batch.clear();
  wake_.notify_one();
}

void Outbox::send(Item item) {
  {
    std::lock_guard lock(mutex_);
    if (waiting_.size() >= capacity_) {
      ++dropped_;
      return;
    }
    waiting_.push_back(std::move(item));
  }
  wake_.notify_one();
}

bool Outbox::drain(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  return drained_.wait_for(lock, timeout, [&] { return waiting_.empty() && in_flight_ == 0; });
}

std::optional<Error> Outbox::last_error() const {
  std::lock_guard lock(mutex_);
  return last_error_;
}

namespace {

// Whether a write that failed so may succeed later, once the link or the server is back.
bool for_want_of_a_link(const Error& error) {
  return error.kind == ErrorKind::timeout || error.kind == ErrorKind::connection ||
         error.kind == ErrorKind::no_responders;
}

}  // namespace

bool Outbox::put(const Put& item) {
  Status status = bucket_.put(item.key, item.value).status();
  if (status.ok()) return true;
  if (for_want_of_a_link(status.error())) return false;
  ++failed_;  // refused for good: not written again
  std::lock_guard lock(mutex_);
  last_error_ = status.error();
  return true;
}

void Outbox::retry() {
  while (!retry_.empty() && !abandon_) {
    if (!put(retry_.front())) return;  // still no link
    retry_.pop_front();
  }
  if (abandon_) {
    dropped_ += retry_.size();
    retry_.clear();
  }
}

void Outbox::write() {
  std::vector<Item> taken;
  while (true) {
    {
      std::unique_lock lock(mutex_);
      in_flight_ = retry_.size();
      drained_.notify_all();
      const auto ready = [&] { return stopping_ || !waiting_.empty(); };
      if (retry_.empty()) {
        wake_.wait(lock, ready);
      } else {
        wake_.wait_for(lock, kRetryWait, ready);
      }
      if (stopping_ && waiting_.empty()) {
        dropped_ += retry_.size();  // the final drain ran out with these still unwritten
        return;
      }
      taken.swap(waiting_);
      in_flight_ = taken.size() + retry_.size();
    }
    retry();
    for (Item& item : taken) {
      if (abandon_) {
        ++dropped_;
        continue;
      }
      if (const Put* p = std::get_if<Put>(&item)) {
        // In order: a put waits behind those still to be retried.
        if (!retry_.empty() || !put(*p)) {
          if (retry_.size() >= capacity_) {
            retry_.pop_front();
            ++dropped_;
          }
          retry_.push_back(std::move(*p));
        }
        continue;
      }
      Status status =
          std::visit(Overloaded{
                         [&](const Publish& publish) {
                           return connection_.publish(publish.subject, publish.data);
                         },
                         [&](const Reply& reply) { return reply.to->respond(reply.data); },
                         [](const Put&) { return Status(); },
                     },
                     item);
      if (!status.ok()) {
        ++failed_;
        std::lock_guard lock(mutex_);
        last_error_ = status.error();
      }
    }
    taken.clear();
  }
}

}  // namespace improv::net
