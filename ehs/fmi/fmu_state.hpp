#pragma once
/// \file The bytes of a saved FMU state (fmi2GetFMUstate, fmi2SerializeFMUstate): a header that
/// names the format, the FMU and the interface and carries a checksum, then the fields one after
/// the other, little-endian whatever the machine. fmu.cpp writes and checks the fields; this
/// file is the framing, which the fuzz target (fuzz/fuzz_fmu_state.cpp) shares.
///
/// Header (40 bytes):
///   0  magic "ehsFMUst"     8  format version (u32)   12  FMU kind (u32: 0 controller, 1 plant,
///   2 reference)   16  total size in bytes (u64)   24  interface hash (u64)   32  checksum (u64)

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

namespace ehs::fmi::state {

inline constexpr std::uint64_t kMagic = 0x74734d5546736865ULL;  // "ehsFMUst", little-endian
inline constexpr std::uint32_t kFormatVersion = 1;
inline constexpr std::size_t kHeaderSize = 40;
inline constexpr std::size_t kChecksumOffset = 32;

[[nodiscard]] inline std::uint64_t load_u64(const unsigned char* p) noexcept {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}
[[nodiscard]] inline std::uint32_t load_u32(const unsigned char* p) noexcept {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}
inline void store_u64(unsigned char* p, std::uint64_t v) noexcept {
  for (int i = 0; i < 8; ++i, v >>= 8) p[i] = static_cast<unsigned char>(v & 0xFF);
}

/// FNV-1a (64-bit) over every byte but the checksum's own 8. Each step (xor with a byte, then
/// multiply by an odd prime modulo 2^64) is a bijection of the running value, so a state that
/// differs from a saved one in a single byte always has another checksum.
[[nodiscard]] inline std::uint64_t checksum(const unsigned char* bytes, std::size_t size) noexcept {
  std::uint64_t h = 14695981039346656037ULL;
  for (std::size_t i = 0; i < size; ++i) {
    if (i >= kChecksumOffset && i < kChecksumOffset + 8) continue;
    h ^= bytes[i];
    h *= 1099511628211ULL;
  }
  return h;
}

/// Appends fields; finish() writes the header.
class Writer {
 public:
  Writer() : bytes_(kHeaderSize, 0) {}
  void u8(std::uint8_t v) { bytes_.push_back(v); }
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i, v >>= 8) bytes_.push_back(static_cast<unsigned char>(v & 0xFF));
  }
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i, v >>= 8) bytes_.push_back(static_cast<unsigned char>(v & 0xFF));
  }
  void f64(double v) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof bits);
    u64(bits);
  }
  /// The whole state, header and checksum included.
  [[nodiscard]] std::vector<unsigned char> finish(std::uint32_t kind, std::uint64_t interface_hash) && {
    unsigned char* p = bytes_.data();
    store_u64(p, kMagic);
    for (int i = 0; i < 4; ++i) p[8 + i] = static_cast<unsigned char>((kFormatVersion >> (8 * i)) & 0xFF);
    for (int i = 0; i < 4; ++i) p[12 + i] = static_cast<unsigned char>((kind >> (8 * i)) & 0xFF);
    store_u64(p + 16, bytes_.size());
    store_u64(p + 24, interface_hash);
    store_u64(p + kChecksumOffset, checksum(p, bytes_.size()));
    return std::move(bytes_);
  }

 private:
  std::vector<unsigned char> bytes_;
};

/// Why a state's header is refused, or "" when it is one of (kind, interface_hash)'s.
[[nodiscard]] inline std::string check_header(const unsigned char* bytes, std::size_t size, std::uint32_t kind,
                                              std::uint64_t interface_hash) {
  if (size < kHeaderSize) {
    return "the state is " + std::to_string(size) + " bytes, shorter than its " + std::to_string(kHeaderSize) +
           "-byte header";
  }
  if (load_u64(bytes) != kMagic) return "the bytes are not an ehsctl FMU state (no \"ehsFMUst\" at byte 0)";
  if (const std::uint32_t v = load_u32(bytes + 8); v != kFormatVersion) {
    return "format version " + std::to_string(v) + ": this FMU reads version " + std::to_string(kFormatVersion);
  }
  if (const std::uint32_t k = load_u32(bytes + 12); k != kind) {
    return "the state is of FMU kind " + std::to_string(k) + ", this FMU is kind " + std::to_string(kind) +
           " (0 controller, 1 plant, 2 reference)";
  }
  if (const std::uint64_t n = load_u64(bytes + 16); n != size) {
    return "the header says " + std::to_string(n) + " bytes, there are " + std::to_string(size);
  }
  if (load_u64(bytes + 24) != interface_hash) {
    return "the state is of another interface (another scenario's controller type, or another build's FMU)";
  }
  if (load_u64(bytes + kChecksumOffset) != checksum(bytes, size)) {
    return "the checksum does not match the bytes (the state was changed or corrupted)";
  }
  return "";
}

/// Reads the fields after the header; each read fails past the end.
class Reader {
 public:
  Reader(const unsigned char* bytes, std::size_t size) : p_(bytes), size_(size), pos_(kHeaderSize) {}
  [[nodiscard]] std::size_t offset() const noexcept { return pos_; }
  [[nodiscard]] bool at_end() const noexcept { return pos_ == size_; }
  [[nodiscard]] bool u8(std::uint8_t& v) noexcept {
    if (size_ - pos_ < 1) return false;
    v = p_[pos_++];
    return true;
  }
  [[nodiscard]] bool u32(std::uint32_t& v) noexcept {
    if (size_ - pos_ < 4) return false;
    v = load_u32(p_ + pos_);
    pos_ += 4;
    return true;
  }
  [[nodiscard]] bool u64(std::uint64_t& v) noexcept {
    if (size_ - pos_ < 8) return false;
    v = load_u64(p_ + pos_);
    pos_ += 8;
    return true;
  }
  [[nodiscard]] bool f64(double& v) noexcept {
    std::uint64_t bits = 0;
    if (!u64(bits)) return false;
    std::memcpy(&v, &bits, sizeof v);
    return true;
  }

 private:
  const unsigned char* p_;
  std::size_t size_;
  std::size_t pos_;
};

}  // namespace ehs::fmi::state
