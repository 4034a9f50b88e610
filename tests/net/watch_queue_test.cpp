// net::WatchQueue: the lock-free hand-over from a watcher's thread to its consumer.

#include "net/watch_queue.h"

#include <gtest/gtest.h>

#include <string>
#include <thread>

namespace improv::net {
namespace {

WatchEvent entry(std::string key, std::uint64_t revision) {
  return Entry{std::move(key), "v", revision, Operation::put};
}

TEST(NetWatchQueue, PopsInOrderAndRefusesAPushWhenFull) {
  WatchQueue queue(2);
  EXPECT_FALSE(queue.pop());
  WatchEvent first = entry("a", 1), second = InitialValuesDone{}, third = entry("c", 3);
  ASSERT_TRUE(queue.try_push(first));
  ASSERT_TRUE(queue.try_push(second));
  EXPECT_FALSE(queue.try_push(third));
  EXPECT_EQ(std::get<Entry>(third).key, "c");  // left as it was

  auto popped = queue.pop();
  ASSERT_TRUE(popped);
  EXPECT_EQ(std::get<Entry>(*popped).key, "a");
  ASSERT_TRUE(queue.try_push(third));
  EXPECT_TRUE(std::holds_alternative<InitialValuesDone>(*queue.pop()));
  EXPECT_EQ(std::get<Entry>(*queue.pop()).revision, 3u);
  EXPECT_FALSE(queue.pop());
}

TEST(NetWatchQueue, CarriesEveryEventFromOneThreadToAnotherInOrder) {
  WatchQueue queue(8);
  constexpr std::uint64_t kEvents = 100000;
  std::thread producer([&] {
    for (std::uint64_t revision = 1; revision <= kEvents; ++revision) {
      WatchEvent event = entry("k", revision);
      while (!queue.try_push(event)) std::this_thread::yield();
    }
  });
  std::uint64_t expected = 1;
  while (expected <= kEvents) {
    if (auto event = queue.pop()) {
      ASSERT_EQ(std::get<Entry>(*event).revision, expected);
      ++expected;
    } else {
      std::this_thread::yield();
    }
  }
  producer.join();
}

}  // namespace
}  // namespace improv::net
