/// @file sha256.hpp
/// SHA-256 (FIPS 180-4, identical to FIPS 180-2 for this function), used as the content key of
/// stored mesh bytes. Written here rather than taken from a crypto library because it is the
/// only primitive storage needs and SQLite ships none; it is tested against the FIPS 180-2
/// example vectors.
///
/// Thread safety: pure functions; a Sha256 object is used by one thread at a time.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace afford::storage {

/// Incremental SHA-256.
class Sha256 {
 public:
  Sha256();
  /// Appends bytes to the message. Precondition: digest() not yet called.
  void update(std::string_view bytes);
  /// Finishes the message and returns the 32-byte digest. Call at most once.
  std::array<std::uint8_t, 32> digest();

 private:
  void compress(const std::uint8_t* block);
  std::array<std::uint32_t, 8> state_;
  std::array<std::uint8_t, 64> buffer_{};
  std::size_t buffered_ = 0;
  std::uint64_t length_ = 0;  ///< bytes so far
  bool finished_ = false;
};

/// The SHA-256 of `bytes` as 64 lower-case hexadecimal digits.
std::string sha256Hex(std::string_view bytes);

}  // namespace afford::storage
