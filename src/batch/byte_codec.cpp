#include "byte_codec.hpp"

#include <zlib.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <utility>

#include "cyclik/kinematics/error.hpp"

namespace cyclik::batch {

std::uint32_t crc32Of(const void* data, std::size_t size) {
  uLong crc = crc32(0L, Z_NULL, 0);
  const auto* bytes = static_cast<const Bytef*>(data);
  while (size > 0) {
    const auto piece = static_cast<uInt>(std::min<std::size_t>(size, 1u << 30));
    crc = crc32(crc, bytes, piece);
    bytes += piece;
    size -= piece;
  }
  return static_cast<std::uint32_t>(crc);
}

std::string fileDigest(const std::string& path) {
  const std::string bytes = readTextFile(path);
  char text[32];
  std::snprintf(text, sizeof text, "crc32:%08x:", crc32Of(bytes.data(), bytes.size()));
  return text + std::to_string(bytes.size());
}

std::uint64_t mixSeed(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

void putLe(std::uint8_t* out, std::uint64_t value, int bytes) {
  for (int i = 0; i < bytes; ++i) out[i] = static_cast<std::uint8_t>(value >> (8 * i));
}

std::uint64_t getLe(const std::uint8_t* in, int bytes) {
  std::uint64_t value = 0;
  for (int i = 0; i < bytes; ++i) value |= static_cast<std::uint64_t>(in[i]) << (8 * i);
  return value;
}

void ByteWriter::uint(std::uint64_t value, int bytes) {
  std::uint8_t le[8];
  putLe(le, value, bytes);
  out_.insert(out_.end(), le, le + bytes);
}

void ByteWriter::f64(double value) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &value, sizeof bits);
  u64(bits);
}

void ByteWriter::text(const std::string& s) {
  u64(s.size());
  raw(s.data(), s.size());
}

void ByteWriter::raw(const void* data, std::size_t size) {
  const auto* bytes = static_cast<const std::uint8_t*>(data);
  out_.insert(out_.end(), bytes, bytes + size);
}

std::uint64_t ByteReader::uint(int bytes) {
  return getLe(raw(static_cast<std::size_t>(bytes)), bytes);
}

double ByteReader::f64() {
  const std::uint64_t bits = u64();
  double value = 0;
  std::memcpy(&value, &bits, sizeof value);
  return value;
}

std::string ByteReader::text() {
  const std::uint64_t size = u64();
  need(size);
  const auto* bytes = raw(size);
  return std::string(reinterpret_cast<const char*>(bytes), size);
}

const std::uint8_t* ByteReader::raw(std::size_t size) {
  need(size);
  const std::uint8_t* at = in_.data() + at_;
  at_ += size;
  return at;
}

void ByteReader::need(std::size_t size) const {
  if (size > left()) fail("is truncated (" + std::to_string(in_.size()) + " bytes)");
}

void ByteReader::fail(const std::string& why) const { throw Error("", element_, prefix_ + why); }

}  // namespace cyclik::batch
