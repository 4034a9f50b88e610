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

void Outbox::write() {
  std::vector<Item> taken;
  while (true) {
    {
      std::unique_lock lock(mutex_);
      in_flight_ = 0;
      drained_.notify_all();
      wake_.wait(lock, [&] { return stopping_ || !waiting_.empty(); });
      if (waiting_.empty()) return;  // stopping, and nothing waits
      taken.swap(waiting_);
      in_flight_ = taken.size();
    }
    for (Item& item : taken) {
      if (abandon_) {
        ++dropped_;
        continue;
      }
      Status status =
          std::visit(Overloaded{
                         [&](const Put& put) { return bucket_.put(put.key, put.value).status(); },
                         [&](const Publish& publish) {
                           return connection_.publish(publish.subject, publish.data);
                         },
                         [&](const Reply& reply) { return reply.to->respond(reply.data); },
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
