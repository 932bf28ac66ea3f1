// ByteWriter / ByteReader: the field-by-field binary encoding of checkpoints. Numbers are stored
// in the machine's own representation (the file header records the byte order and the sizes, and
// a reader refuses a file from a different kind of machine); every read is bounds-checked, so a
// damaged or truncated payload throws instead of reading past its end.
#pragma once

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace io {

// A payload that does not decode (truncated, damaged, or from another version).
class CorruptData : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ByteWriter {
 public:
  template <class T>
  void value(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const char*>(&v);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
  }
  // A vector of plain values: its length, then its elements as they lie in memory.
  template <class T>
  void values(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    value<std::uint64_t>(v.size());
    const auto* p = reinterpret_cast<const char*>(v.data());
    bytes_.insert(bytes_.end(), p, p + v.size() * sizeof(T));
  }
  void text(const std::string& s) {
    value<std::uint64_t>(s.size());
    bytes_.insert(bytes_.end(), s.begin(), s.end());
  }
  const std::vector<char>& bytes() const { return bytes_; }

 private:
  std::vector<char> bytes_;
};

class ByteReader {
 public:
  ByteReader(const char* data, std::size_t size) : data_(data), size_(size) {}

  template <class T>
  T value() {
    static_assert(std::is_trivially_copyable_v<T>);
    T v;
    std::memcpy(&v, take(sizeof(T)), sizeof(T));
    return v;
  }
  template <class T>
  void value(T& v) {
    v = value<T>();
  }
  template <class T>
  void values(std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const std::uint64_t n = value<std::uint64_t>();
    if (n > (size_ - pos_) / sizeof(T)) throw CorruptData("an array runs past the end of the data");
    v.resize(n);
    if (n) std::memcpy(v.data(), take(n * sizeof(T)), n * sizeof(T));
  }
  std::string text() {
    const std::uint64_t n = value<std::uint64_t>();
    if (n > size_ - pos_) throw CorruptData("a string runs past the end of the data");
    const char* p = take(n);
    return std::string(p, p + n);
  }
  bool at_end() const { return pos_ == size_; }

 private:
  const char* take(std::size_t n) {
    if (n > size_ - pos_) throw CorruptData("the data ends early");
    const char* p = data_ + pos_;
    pos_ += n;
    return p;
  }
  const char* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

// CRC-32 (IEEE 802.3, the polynomial of zip and PNG) of a byte range.
std::uint32_t crc32(const char* data, std::size_t size);

}  // namespace io
