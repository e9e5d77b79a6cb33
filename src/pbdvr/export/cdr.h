#pragma once
// OMG CDR (XCDR1, little-endian) as ROS 2 writes its messages: a 4-byte encapsulation header
// (0x00 0x01 0x00 0x00), then every primitive aligned to its own size counted from the end of
// that header; strings as a uint32 length that includes the terminating NUL, the bytes and the
// NUL; sequences as a uint32 element count followed by the elements.

#include <cstdint>
#include <string_view>
#include <vector>

namespace pbdvr::exporter {

class CdrWriter {
 public:
  CdrWriter();
  void Bool(bool v);
  void Uint8(uint8_t v);
  void Int32(int32_t v);
  void Uint32(uint32_t v);
  void Float32(float v);
  void Float64(double v);
  void String(std::string_view v);
  void SequenceLength(uint32_t n);  // then write the n elements
  void Float64Sequence(const std::vector<double>& v);
  const std::vector<uint8_t>& bytes() const { return bytes_; }
  std::vector<uint8_t> Take() { return std::move(bytes_); }

 private:
  void Align(std::size_t n);
  void Raw(const void* p, std::size_t n);
  std::vector<uint8_t> bytes_;
};

}  // namespace pbdvr::exporter
