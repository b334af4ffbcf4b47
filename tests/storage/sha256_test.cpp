// SHA-256 against the FIPS 180-2 example vectors (appendix B) and incremental updates.
#include <gtest/gtest.h>

#include <string>

#include "afford/storage/sha256.hpp"

namespace afford::storage {
namespace {

TEST(Sha256, Fips180_2Vectors) {
  EXPECT_EQ(sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256Hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  EXPECT_EQ(sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST(Sha256, IncrementalUpdatesGiveTheSameDigest) {
  const std::string message(1000, 'x');
  for (std::size_t chunk : {1u, 3u, 55u, 56u, 63u, 64u, 65u, 999u}) {
    Sha256 h;
    for (std::size_t at = 0; at < message.size(); at += chunk)
      h.update(std::string_view(message).substr(at, chunk));
    const auto digest = h.digest();
    std::string hex;
    for (auto b : digest) hex += "0123456789abcdef"[b >> 4], hex += "0123456789abcdef"[b & 15];
    EXPECT_EQ(hex, sha256Hex(message)) << "chunk " << chunk;
  }
}

}  // namespace
}  // namespace afford::storage
