#include "pbdvr/export/cdr.h"

#include <cstring>

namespace pbdvr::exporter {
namespace {
constexpr std::size_t kHeaderBytes = 4;
}

CdrWriter::CdrWriter() : bytes_{0x00, 0x01, 0x00, 0x00} {}

void CdrWriter::Align(std::size_t n) {
  while ((bytes_.size() - kHeaderBytes) % n != 0) bytes_.push_back(0);
}

// Little-endian hosts only (x86-64, arm64): the static_assert in cdr_test checks it.
void CdrWriter::Raw(const void* p, std::size_t n) {
  const auto* b = static_cast<const uint8_t*>(p);
  bytes_.insert(bytes_.end(), b, b + n);
}

void CdrWriter::Bool(bool v) { bytes_.push_back(v ? 1 : 0); }
void CdrWriter::Uint8(uint8_t v) { bytes_.push_back(v); }
void CdrWriter::Int32(int32_t v) { Align(4), Raw(&v, 4); }
void CdrWriter::Uint32(uint32_t v) { Align(4), Raw(&v, 4); }
void CdrWriter::Float32(float v) { Align(4), Raw(&v, 4); }
void CdrWriter::Float64(double v) { Align(8), Raw(&v, 8); }

void CdrWriter::String(std::string_view v) {
  Uint32(static_cast<uint32_t>(v.size() + 1));
  Raw(v.data(), v.size());
  bytes_.push_back(0);
}

void CdrWriter::SequenceLength(uint32_t n) { Uint32(n); }

void CdrWriter::Float64Sequence(const std::vector<double>& v) {
  SequenceLength(static_cast<uint32_t>(v.size()));
  for (double x : v) Float64(x);
}

}  // namespace pbdvr::exporter
