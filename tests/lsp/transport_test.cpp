#include "lsp/transport.h"

#include <gtest/gtest.h>

#include <sstream>

namespace improv::lsp {
namespace {

TEST(Transport, ReadsFramedMessagesOneAfterAnother) {
  std::istringstream in(frame("{\"a\":1}") + frame("{}") +
                        "content-length: 2\nContent-Type: application/vscode-jsonrpc; "
                        "charset=utf-8\n\n[]");
  FrameReader reader(in);
  Frame first = reader.next();
  EXPECT_EQ(first.kind, Frame::Kind::message);
  EXPECT_EQ(first.body, "{\"a\":1}");
  EXPECT_EQ(reader.next().body, "{}");
  Frame third = reader.next();  // a header's name in any case, and lines ended by \n alone
  EXPECT_EQ(third.kind, Frame::Kind::message);
  EXPECT_EQ(third.body, "[]");
  EXPECT_EQ(reader.next().kind, Frame::Kind::end);
}

TEST(Transport, AMalformedHeaderIsAnErrorAndTheNextMessageIsRead) {
  std::istringstream in("Content-Length: twelve\r\n\r\n" + std::string("garbage\r\n\r\n") +
                        frame("{}"));
  FrameReader reader(in);
  EXPECT_EQ(reader.next().kind, Frame::Kind::error);  // not a number
  EXPECT_EQ(reader.next().kind, Frame::Kind::error);  // no colon
  Frame next = reader.next();
  EXPECT_EQ(next.kind, Frame::Kind::message);
  EXPECT_EQ(next.body, "{}");
}

TEST(Transport, ATooLongBodyIsSkippedNotHeld) {
  std::string big(2000, 'x');
  std::istringstream in(frame(big) + frame("{}"));
  FrameReader reader(in, 1000);
  Frame skipped = reader.next();
  EXPECT_EQ(skipped.kind, Frame::Kind::error);
  EXPECT_LT(skipped.body.size(), 100u);
  EXPECT_EQ(reader.next().body, "{}");
}

TEST(Transport, AHugeLengthNeverAllocatesIt) {
  std::istringstream in("Content-Length: 18446744073709551615\r\n\r\n{}");
  FrameReader reader(in);
  EXPECT_EQ(reader.next().kind, Frame::Kind::error);
  EXPECT_EQ(reader.next().kind, Frame::Kind::end);
}

TEST(Transport, AnEndInsideAMessageIsAnError) {
  std::istringstream header("Content-Length: 10\r\n");
  EXPECT_EQ(FrameReader(header).next().kind, Frame::Kind::error);
  std::istringstream body("Content-Length: 10\r\n\r\n{}");
  EXPECT_EQ(FrameReader(body).next().kind, Frame::Kind::error);
}

TEST(Transport, AHeaderWithoutEndIsBounded) {
  std::istringstream in(std::string(100000, 'h') + "\r\n\r\n" + frame("{}"));
  FrameReader reader(in);
  EXPECT_EQ(reader.next().kind, Frame::Kind::error);
  EXPECT_EQ(reader.next().body, "{}");
}

}  // namespace
}  // namespace improv::lsp
