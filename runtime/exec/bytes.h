#pragma once
// Little-endian byte strings: bounds-checked writes and reads of plain values, and the FNV-1a 64
// hash. Shared by the recovery file's framing (runtime/recovery/store_format.h), the encoded
// chunks a pass hands to other processes and the checkpoint (runtime/exec/chunk_exchange.h).

#include <bit>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

namespace lc::runtime {

static_assert(std::endian::native == std::endian::little,
              "lcrun's files and messages are little-endian; add byte swapping for this host");

inline constexpr uint64_t kFnv1a64Offset = 0xcbf29ce484222325ull;
/// FNV-1a 64 of the bytes (the recovery file's and the checkpoint's checksum), continuing from
/// `state` (the hash of the bytes before them; the offset basis for none).
inline uint64_t fnv1a64(std::string_view bytes, uint64_t state = kFnv1a64Offset) {
  uint64_t h = state;
  for (const char ch : bytes) {
    h ^= static_cast<uint8_t>(ch);
    h *= 0x100000001b3ull;
  }
  return h;
}

class ByteWriter {
 public:
  template <class T>
  void put(T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    bytes_.append(b, sizeof(T));
  }
  void putBytes(const void* p, std::size_t n) { bytes_.append(static_cast<const char*>(p), n); }
  void putString(const std::string& s) {
    put<uint32_t>(static_cast<uint32_t>(s.size()));
    bytes_ += s;
  }
  std::string& bytes() { return bytes_; }

 private:
  std::string bytes_;
};

/// Bounds-checked reads; after the first failure every read fails and returns zeros.
class ByteReader {
 public:
  ByteReader(std::string_view bytes, std::size_t pos) : bytes_(bytes), pos_(pos) {}
  template <class T>
  T get() {
    T v{};
    if (ok_ && pos_ + sizeof(T) <= bytes_.size()) {
      std::memcpy(&v, bytes_.data() + pos_, sizeof(T));
      pos_ += sizeof(T);
    } else {
      ok_ = false;
    }
    return v;
  }
  std::string_view getBytes(std::size_t n) {
    if (!ok_ || n > bytes_.size() - pos_) {
      ok_ = false;
      return {};
    }
    pos_ += n;
    return bytes_.substr(pos_ - n, n);
  }
  std::string getString(std::size_t max_len) {
    const auto n = get<uint32_t>();
    if (n > max_len) ok_ = false;
    return std::string(getBytes(ok_ ? n : 0));
  }
  bool ok() const { return ok_; }
  void invalidate() { ok_ = false; }
  std::size_t pos() const { return pos_; }

 private:
  std::string_view bytes_;
  std::size_t pos_;
  bool ok_ = true;
};

}  // namespace lc::runtime
