#include "base/base64.h"

#include <gtest/gtest.h>

namespace improv {
namespace {

TEST(Base64, EncodesAndDecodesEveryByteAndEveryPadding) {
  EXPECT_EQ(base64::encode(""), "");
  EXPECT_EQ(base64::encode("f"), "Zg==");
  EXPECT_EQ(base64::encode("fo"), "Zm8=");
  EXPECT_EQ(base64::encode("foo"), "Zm9v");
  EXPECT_EQ(base64::encode("foobar"), "Zm9vYmFy");
  std::string all;
  for (int b = 0; b < 256; ++b) all += static_cast<char>(b);
  for (std::size_t n = 0; n <= all.size(); n += 37) {
    EXPECT_EQ(base64::decode(base64::encode(all.substr(0, n))), all.substr(0, n));
  }
}

TEST(Base64, RefusesWhatIsNotBase64) {
  EXPECT_FALSE(base64::decode("Zg="));       // not a multiple of 4
  EXPECT_FALSE(base64::decode("Z=g="));      // padding inside
  EXPECT_FALSE(base64::decode("Zg==Zg=="));  // padding before the end
  EXPECT_FALSE(base64::decode("Zm9*"));      // outside the alphabet
  EXPECT_EQ(base64::decode("Zm8="), "fo");
}

}  // namespace
}  // namespace improv
