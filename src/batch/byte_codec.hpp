#pragma once

// What the batch jobs and the chunk store share (private to cyclik::batch): little-endian
// fixed-width integers and doubles by their IEEE 754 bits, whatever the host; zlib's CRC-32;
// the digest of an input file for a job's fingerprint; seeds derived from (seed, index).

#include <cstddef>
#include <cstdint>
#include <string>

#include "cyclik/batch/job.hpp"

namespace cyclik::batch {

/// zlib's CRC-32 of `size` bytes (fed in pieces: crc32() takes an unsigned int length).
std::uint32_t crc32Of(const void* data, std::size_t size);

/// "crc32:XXXXXXXX:N": zlib's CRC-32 of the file's bytes and their count N.
/// @throws cyclik::Error naming the file if it cannot be read.
std::string fileDigest(const std::string& path);

/// splitmix64's finalizer (Steele, Lea, Flood 2014): a bijection of 64-bit words whose outputs
/// for consecutive inputs are far apart, for seeds derived from (seed, index).
std::uint64_t mixSeed(std::uint64_t x);

/// The low `bytes` bytes of `value` at `out`, least significant first.
void putLe(std::uint8_t* out, std::uint64_t value, int bytes);
std::uint64_t getLe(const std::uint8_t* in, int bytes);

/// Appends to a chunk result.
class ByteWriter {
 public:
  explicit ByteWriter(ChunkBytes& out) : out_(out) {}
  void uint(std::uint64_t value, int bytes);  ///< the low `bytes` bytes, little-endian
  void u64(std::uint64_t value) { uint(value, 8); }
  void i64(std::int64_t value) { u64(static_cast<std::uint64_t>(value)); }
  void f64(double value);
  void text(const std::string& s);  ///< its length (u64), then its bytes
  void raw(const void* data, std::size_t size);

 private:
  ChunkBytes& out_;
};

/// Reads a chunk result; every read past its end, and fail(), throws cyclik::Error with
/// `element` (e.g. "chunk 3") and `prefix` + the reason as its message.
class ByteReader {
 public:
  ByteReader(const ChunkBytes& in, std::string element, std::string prefix)
      : in_(in), element_(std::move(element)), prefix_(std::move(prefix)) {}
  std::uint64_t uint(int bytes);
  std::uint64_t u64() { return uint(8); }
  std::int64_t i64() { return static_cast<std::int64_t>(u64()); }
  double f64();
  std::string text();
  /// The next `size` bytes, which the reader then skips.
  const std::uint8_t* raw(std::size_t size);
  std::size_t left() const { return in_.size() - at_; }
  [[noreturn]] void fail(const std::string& why) const;

 private:
  void need(std::size_t size) const;
  const ChunkBytes& in_;
  std::string element_, prefix_;
  std::size_t at_ = 0;
};

}  // namespace cyclik::batch
