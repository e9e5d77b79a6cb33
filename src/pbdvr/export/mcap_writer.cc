#include "pbdvr/export/mcap_writer.h"

#include <algorithm>
#include <cstring>

#include <lz4frame.h>
#include <zlib.h>
#include <zstd.h>

#include "pbdvr/core/error.h"

namespace pbdvr::exporter {
namespace {

enum Op : uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

constexpr uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};

// Little-endian field encoding of the spec's Serialization section.
class Bytes {
 public:
  void U8(uint8_t v) { b_.push_back(v); }
  void U16(uint16_t v) { Int(v, 2); }
  void U32(uint32_t v) { Int(v, 4); }
  void U64(uint64_t v) { Int(v, 8); }
  void Str(const std::string& s) { U32(static_cast<uint32_t>(s.size())), Raw(s.data(), s.size()); }
  void Raw(const void* p, std::size_t n) {
    if (n == 0) return;
    const auto* c = static_cast<const uint8_t*>(p);
    b_.insert(b_.end(), c, c + n);
  }
  void Append(const Bytes& o) { Raw(o.b_.data(), o.b_.size()); }
  // A uint32 byte-length prefix for a Map or Array built in `body`.
  void Prefixed32(const Bytes& body) { U32(static_cast<uint32_t>(body.size())), Append(body); }
  std::size_t size() const { return b_.size(); }
  const std::vector<uint8_t>& data() const { return b_; }
  void Clear() { b_.clear(); }

 private:
  void Int(uint64_t v, int n) {
    for (int i = 0; i < n; ++i) b_.push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
  std::vector<uint8_t> b_;
};

Bytes Record(uint8_t op, const Bytes& content) {
  Bytes r;
  r.U8(op);
  r.U64(content.size());
  r.Append(content);
  return r;
}

uint32_t Crc(uint32_t crc, const std::vector<uint8_t>& b) {
  return static_cast<uint32_t>(crc32(crc, b.data(), static_cast<uInt>(b.size())));
}

std::vector<uint8_t> Compress(McapCompression c, const std::vector<uint8_t>& in) {
  if (c == McapCompression::kNone) return in;
  std::vector<uint8_t> out;
  if (c == McapCompression::kZstd) {
    out.resize(ZSTD_compressBound(in.size()));
    const std::size_t n = ZSTD_compress(out.data(), out.size(), in.data(), in.size(), 3);
    if (ZSTD_isError(n)) Fail("zstd: {}", ZSTD_getErrorName(n));
    out.resize(n);
    return out;
  }
  out.resize(LZ4F_compressFrameBound(in.size(), nullptr));
  const std::size_t n = LZ4F_compressFrame(out.data(), out.size(), in.data(), in.size(), nullptr);
  if (LZ4F_isError(n)) Fail("lz4: {}", LZ4F_getErrorName(n));
  out.resize(n);
  return out;
}

struct ChunkIndexEntry {
  uint64_t start_time = 0, end_time = 0, offset = 0, length = 0;
  std::map<uint16_t, uint64_t> index_offsets;
  uint64_t index_length = 0, compressed_size = 0, uncompressed_size = 0;
};

}  // namespace

struct McapWriter::Impl {
  std::ostream* out;
  McapWriterOptions options;
  uint64_t position = 0;
  uint32_t data_crc = 0;                 // of everything written before Data End
  std::vector<Bytes> schemas, channels;  // their records, repeated in the summary
  std::map<uint16_t, uint32_t> sequence;
  std::map<uint16_t, uint64_t> channel_counts;
  uint64_t messages = 0, first_time = UINT64_MAX, last_time = 0;
  // The open chunk: its records, time range and per-channel (log_time, offset) index.
  Bytes chunk;
  uint64_t chunk_start = UINT64_MAX, chunk_end = 0;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> chunk_index;
  std::vector<ChunkIndexEntry> chunk_entries;
  bool finished = false;

  void Write(const Bytes& b, bool data_section = true) {
    out->write(reinterpret_cast<const char*>(b.data().data()),
               static_cast<std::streamsize>(b.size()));
    if (!*out) Fail("MCAP: write failed");
    if (data_section) data_crc = Crc(data_crc, b.data());
    position += b.size();
  }

  void FlushChunk() {
    if (chunk.size() == 0) return;
    const std::vector<uint8_t> packed = Compress(options.compression, chunk.data());
    Bytes c;
    c.U64(chunk_start), c.U64(chunk_end), c.U64(chunk.size());
    c.U32(Crc(0, chunk.data()));
    c.Str(options.compression == McapCompression::kNone ? "" : ToString(options.compression));
    c.U64(packed.size());
    c.Raw(packed.data(), packed.size());
    ChunkIndexEntry e;
    e.start_time = chunk_start, e.end_time = chunk_end, e.offset = position;
    e.compressed_size = packed.size(), e.uncompressed_size = chunk.size();
    const Bytes record = Record(kChunk, c);
    e.length = record.size();
    Write(record);
    const uint64_t index_start = position;
    for (const auto& [channel, entries] : chunk_index) {
      Bytes m, array;
      m.U16(channel);
      for (const auto& [t, off] : entries) array.U64(t), array.U64(off);
      m.Prefixed32(array);
      e.index_offsets[channel] = position;
      Write(Record(kMessageIndex, m));
    }
    e.index_length = position - index_start;
    chunk_entries.push_back(e);
    chunk.Clear();
    chunk_index.clear();
    chunk_start = UINT64_MAX, chunk_end = 0;
  }
};

McapCompression McapCompressionFromString(const std::string& name) {
  if (const auto c = FromName(name, kMcapCompressionNames)) return *c;
  Fail("unknown MCAP compression '{}' (none, zstd, lz4)", name);
}

std::string ToString(McapCompression c) { return std::string(NameOf(c, kMcapCompressionNames)); }

McapWriter::McapWriter(std::ostream& out, McapWriterOptions options)
    : impl_(std::make_unique<Impl>()) {
  impl_->out = &out;
  impl_->options = std::move(options);
  Bytes magic;
  magic.Raw(kMagic, sizeof kMagic);
  impl_->Write(magic);
  Bytes h;
  h.Str(impl_->options.profile);
  h.Str(impl_->options.library);
  impl_->Write(Record(kHeader, h));
}

McapWriter::~McapWriter() = default;

uint16_t McapWriter::AddSchema(const std::string& name, const std::string& encoding,
                               const std::string& data) {
  const auto id = static_cast<uint16_t>(impl_->schemas.size() + 1);  // 0 means "no schema"
  Bytes s;
  s.U16(id), s.Str(name), s.Str(encoding), s.Str(data);
  impl_->schemas.push_back(Record(kSchema, s));
  impl_->Write(impl_->schemas.back());
  return id;
}

uint16_t McapWriter::AddChannel(uint16_t schema_id, const std::string& topic,
                                const std::string& message_encoding,
                                const std::map<std::string, std::string>& metadata) {
  const auto id = static_cast<uint16_t>(impl_->channels.size() + 1);
  Bytes c, map;
  c.U16(id), c.U16(schema_id), c.Str(topic), c.Str(message_encoding);
  for (const auto& [k, v] : metadata) map.Str(k), map.Str(v);
  c.Prefixed32(map);
  impl_->channels.push_back(Record(kChannel, c));
  impl_->Write(impl_->channels.back());
  impl_->channel_counts[id] = 0;
  return id;
}

void McapWriter::AddMessage(uint16_t channel_id, uint64_t log_time_ns,
                            const std::vector<uint8_t>& data) {
  Impl& m = *impl_;
  if (!m.channel_counts.count(channel_id)) Fail("MCAP: message on unknown channel {}", channel_id);
  Bytes msg;
  msg.U16(channel_id), msg.U32(m.sequence[channel_id]++);
  msg.U64(log_time_ns), msg.U64(log_time_ns);
  msg.Raw(data.data(), data.size());
  m.chunk_index[channel_id].emplace_back(log_time_ns, m.chunk.size());
  m.chunk.Append(Record(kMessage, msg));
  m.chunk_start = std::min(m.chunk_start, log_time_ns);
  m.chunk_end = std::max(m.chunk_end, log_time_ns);
  m.first_time = std::min(m.first_time, log_time_ns);
  m.last_time = std::max(m.last_time, log_time_ns);
  ++m.messages;
  ++m.channel_counts[channel_id];
  if (m.chunk.size() >= m.options.chunk_bytes) m.FlushChunk();
}

uint64_t McapWriter::message_count() const { return impl_->messages; }

void McapWriter::Finish() {
  Impl& m = *impl_;
  if (m.finished) return;
  m.finished = true;
  m.FlushChunk();
  Bytes end;
  end.U32(m.data_crc);
  m.Write(Record(kDataEnd, end), false);

  // Summary: one group per opcode, each remembered for its Summary Offset record.
  const uint64_t summary_start = m.position;
  uint32_t summary_crc = 0;
  auto write_summary = [&](const Bytes& b) {
    summary_crc = Crc(summary_crc, b.data());
    m.Write(b, false);
  };
  std::vector<std::tuple<uint8_t, uint64_t, uint64_t>> groups;
  auto group = [&](uint8_t op, const std::vector<Bytes>& records) {
    if (records.empty()) return;
    const uint64_t start = m.position;
    for (const auto& r : records) write_summary(r);
    groups.emplace_back(op, start, m.position - start);
  };
  group(kSchema, m.schemas);
  group(kChannel, m.channels);
  std::vector<Bytes> indexes;
  for (const auto& e : m.chunk_entries) {
    Bytes c, map;
    c.U64(e.start_time), c.U64(e.end_time), c.U64(e.offset), c.U64(e.length);
    for (const auto& [ch, off] : e.index_offsets) map.U16(ch), map.U64(off);
    c.Prefixed32(map);
    c.U64(e.index_length);
    c.Str(m.options.compression == McapCompression::kNone ? "" : ToString(m.options.compression));
    c.U64(e.compressed_size), c.U64(e.uncompressed_size);
    indexes.push_back(Record(kChunkIndex, c));
  }
  group(kChunkIndex, indexes);
  Bytes stats, counts;
  stats.U64(m.messages);
  stats.U16(static_cast<uint16_t>(m.schemas.size()));
  stats.U32(static_cast<uint32_t>(m.channels.size()));
  stats.U32(0), stats.U32(0);  // attachments, metadata
  stats.U32(static_cast<uint32_t>(m.chunk_entries.size()));
  stats.U64(m.messages ? m.first_time : 0), stats.U64(m.messages ? m.last_time : 0);
  for (const auto& [ch, n] : m.channel_counts) counts.U16(ch), counts.U64(n);
  stats.Prefixed32(counts);
  group(kStatistics, {Record(kStatistics, stats)});

  const uint64_t offsets_start = m.position;
  for (const auto& [op, start, length] : groups) {
    Bytes o;
    o.U8(op), o.U64(start), o.U64(length);
    write_summary(Record(kSummaryOffset, o));
  }
  // The footer's CRC covers the summary through the footer's summary_offset_start field.
  Bytes footer_head;
  footer_head.U8(kFooter);
  footer_head.U64(8 + 8 + 4);
  footer_head.U64(summary_start);
  footer_head.U64(offsets_start);
  summary_crc = Crc(summary_crc, footer_head.data());
  Bytes tail;
  tail.U32(summary_crc);
  tail.Raw(kMagic, sizeof kMagic);
  m.Write(footer_head, false);
  m.Write(tail, false);
  m.out->flush();
  if (!*m.out) Fail("MCAP: write failed");
}

}  // namespace pbdvr::exporter
