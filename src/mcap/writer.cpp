#include "writer.hpp"

#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <stdexcept>

namespace formation::detail::mcap {

namespace {

constexpr char kMagic[] = "\x89MCAP0\r\n";
constexpr std::size_t kChunkBytes = std::size_t{1} << 20;
constexpr int kZstdLevel = 3;

enum Op : std::uint8_t {
  kHeader = 0x01, kFooter = 0x02, kSchema = 0x03, kChannel = 0x04, kMessage = 0x05, kChunk = 0x06,
  kMessageIndex = 0x07, kChunkIndex = 0x08, kStatistics = 0x0B, kSummaryOffset = 0x0E, kDataEnd = 0x0F,
};

// Little-endian fields, as the specification writes every number.
void u8(std::string& b, std::uint8_t v) { b.push_back(static_cast<char>(v)); }
template <class T>
void le(std::string& b, T v) {
  char bytes[sizeof(T)];
  for (std::size_t k = 0; k < sizeof(T); ++k) bytes[k] = static_cast<char>((static_cast<std::uint64_t>(v) >> (8 * k)) & 0xff);
  b.append(bytes, sizeof(T));
}
void str(std::string& b, const std::string& s) {
  le<std::uint32_t>(b, static_cast<std::uint32_t>(s.size()));
  b += s;
}
// A record: opcode, content length, content.
void record(std::string& b, Op op, const std::string& content) {
  u8(b, op);
  le<std::uint64_t>(b, content.size());
  b += content;
}

}  // namespace

std::uint32_t crc32(const std::string& bytes, std::uint32_t crc) {
  return static_cast<std::uint32_t>(
      ::crc32(crc, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(bytes.size())));
}

Writer::Writer(const std::string& library) {
  out_.assign(kMagic, 8);
  std::string h;
  str(h, "");  // profile: none (not ROS)
  str(h, library);
  record(out_, kHeader, h);
}

Writer::~Writer() { ZSTD_freeCCtx(static_cast<ZSTD_CCtx*>(zstd_)); }

std::uint16_t Writer::schema(const std::string& name, const std::string& encoding, const std::string& data) {
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);
  schemas_.push_back({id, name, encoding, data});
  schema_written_.push_back(0);
  return id;
}

std::uint16_t Writer::channel(std::uint16_t schema, const std::string& topic, const std::string& encoding) {
  const auto id = static_cast<std::uint16_t>(channels_.size());
  channels_.push_back({id, schema, topic, encoding});
  channel_written_.push_back(0);
  return id;
}

namespace {

std::string schema_record(std::uint16_t id, const std::string& name, const std::string& encoding, const std::string& data) {
  std::string c;
  le<std::uint16_t>(c, id);
  str(c, name);
  str(c, encoding);
  str(c, data);
  std::string r;
  record(r, kSchema, c);
  return r;
}

std::string channel_record(std::uint16_t id, std::uint16_t schema, const std::string& topic, const std::string& encoding) {
  std::string c;
  le<std::uint16_t>(c, id);
  le<std::uint16_t>(c, schema);
  str(c, topic);
  str(c, encoding);
  le<std::uint32_t>(c, 0);  // metadata: an empty map
  std::string r;
  record(r, kChannel, c);
  return r;
}

}  // namespace

void Writer::message(std::uint16_t channel, std::uint64_t time, const std::string& data) {
  const ChannelRec& ch = channels_.at(channel);
  // Schema and Channel records before the channel's first message in each chunk, so a
  // reader of one chunk alone can decode it.
  if (ch.schema > 0 && !schema_written_[ch.schema - 1]) {
    const SchemaRec& s = schemas_[ch.schema - 1];
    chunk_ += schema_record(s.id, s.name, s.encoding, s.data);
    schema_written_[ch.schema - 1] = 1;
  }
  if (!channel_written_[channel]) {
    chunk_ += channel_record(ch.id, ch.schema, ch.topic, ch.encoding);
    channel_written_[channel] = 1;
  }
  if (chunk_index_.empty()) chunk_start_ = chunk_end_ = time;
  chunk_start_ = std::min(chunk_start_, time);
  chunk_end_ = std::max(chunk_end_, time);
  chunk_index_[channel].emplace_back(time, chunk_.size());
  // The Message record written in place: opcode, length, channel, sequence, the two times, data.
  if (chunk_.capacity() < kChunkBytes + data.size() + 64) chunk_.reserve(kChunkBytes + data.size() + (1 << 16));
  u8(chunk_, kMessage);
  le<std::uint64_t>(chunk_, 2 + 4 + 8 + 8 + data.size());
  le<std::uint16_t>(chunk_, channel);
  le<std::uint32_t>(chunk_, sequence_[channel]++);
  le<std::uint64_t>(chunk_, time);
  le<std::uint64_t>(chunk_, time);
  chunk_ += data;
  if (messages_ == 0) first_ = time;
  first_ = std::min(first_, time);
  last_ = std::max(last_, time);
  ++messages_;
  ++counts_[channel];
  if (chunk_.size() >= kChunkBytes) close_chunk();
}

void Writer::close_chunk() {
  if (chunk_index_.empty()) return;
  // The Chunk record in place: its fields, then the compressed records straight into the file.
  const std::size_t bound = ZSTD_compressBound(chunk_.size());
  const std::size_t at = out_.size();
  u8(out_, kChunk);
  le<std::uint64_t>(out_, 0);  // the length, filled in below
  le<std::uint64_t>(out_, chunk_start_);
  le<std::uint64_t>(out_, chunk_end_);
  le<std::uint64_t>(out_, chunk_.size());
  le<std::uint32_t>(out_, crc32(chunk_));
  str(out_, "zstd");
  const std::size_t size_at = out_.size();
  le<std::uint64_t>(out_, 0);  // the compressed size, filled in below
  const std::size_t data_at = out_.size();
  if (!zstd_) zstd_ = ZSTD_createCCtx();
  out_.resize(data_at + bound);
  const std::size_t n = ZSTD_compressCCtx(static_cast<ZSTD_CCtx*>(zstd_), out_.data() + data_at, bound, chunk_.data(),
                                          chunk_.size(), kZstdLevel);
  if (ZSTD_isError(n)) throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(n));
  out_.resize(data_at + n);
  auto put64 = [&](std::size_t pos, std::uint64_t v) {
    for (int k = 0; k < 8; ++k) out_[pos + static_cast<std::size_t>(k)] = static_cast<char>((v >> (8 * k)) & 0xff);
  };
  put64(at + 1, out_.size() - at - 9);
  put64(size_at, n);
  ChunkIndex ix{chunk_start_, chunk_end_, at, 0, 0, n, chunk_.size(), {}};
  ix.length = out_.size() - ix.offset;  // the Chunk record alone, as the specification counts it
  const std::size_t index_start = out_.size();
  for (const auto& [channel, entries] : chunk_index_) {  // by channel id
    ix.index_offsets[channel] = out_.size();
    std::string m;
    le<std::uint16_t>(m, channel);
    le<std::uint32_t>(m, static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [time, offset] : entries) {
      le<std::uint64_t>(m, time);
      le<std::uint64_t>(m, offset);
    }
    record(out_, kMessageIndex, m);
  }
  ix.index_length = out_.size() - index_start;
  chunks_.push_back(ix);
  chunk_.clear();
  chunk_index_.clear();
  std::fill(schema_written_.begin(), schema_written_.end(), 0);
  std::fill(channel_written_.begin(), channel_written_.end(), 0);
}

std::string Writer::finish() {
  close_chunk();
  // DataEnd: the CRC of everything before it, the magic and header included.
  {
    std::string c;
    le<std::uint32_t>(c, crc32(out_));
    record(out_, kDataEnd, c);
  }
  const std::uint64_t summary_start = out_.size();
  struct Group {
    Op op;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](Op op, auto&& write) {
    const std::uint64_t start = out_.size();
    write();
    if (out_.size() > start) groups.push_back({op, start, out_.size() - start});
  };
  group(kSchema, [&] {
    for (const SchemaRec& s : schemas_) out_ += schema_record(s.id, s.name, s.encoding, s.data);
  });
  group(kChannel, [&] {
    for (const ChannelRec& ch : channels_) out_ += channel_record(ch.id, ch.schema, ch.topic, ch.encoding);
  });
  group(kStatistics, [&] {
    std::string c;
    le<std::uint64_t>(c, messages_);
    le<std::uint16_t>(c, static_cast<std::uint16_t>(schemas_.size()));
    le<std::uint32_t>(c, static_cast<std::uint32_t>(channels_.size()));
    le<std::uint32_t>(c, 0);  // attachments
    le<std::uint32_t>(c, 0);  // metadata
    le<std::uint32_t>(c, static_cast<std::uint32_t>(chunks_.size()));
    le<std::uint64_t>(c, messages_ ? first_ : 0);
    le<std::uint64_t>(c, messages_ ? last_ : 0);
    le<std::uint32_t>(c, static_cast<std::uint32_t>(counts_.size() * 10));
    for (const auto& [channel, count] : counts_) {
      le<std::uint16_t>(c, channel);
      le<std::uint64_t>(c, count);
    }
    record(out_, kStatistics, c);
  });
  group(kChunkIndex, [&] {
    for (const ChunkIndex& ix : chunks_) {
      std::string c;
      le<std::uint64_t>(c, ix.start);
      le<std::uint64_t>(c, ix.end);
      le<std::uint64_t>(c, ix.offset);
      le<std::uint64_t>(c, ix.length);
      le<std::uint32_t>(c, static_cast<std::uint32_t>(ix.index_offsets.size() * 10));
      for (const auto& [channel, offset] : ix.index_offsets) {
        le<std::uint16_t>(c, channel);
        le<std::uint64_t>(c, offset);
      }
      le<std::uint64_t>(c, ix.index_length);
      str(c, "zstd");
      le<std::uint64_t>(c, ix.compressed);
      le<std::uint64_t>(c, ix.uncompressed);
      record(out_, kChunkIndex, c);
    }
  });
  const std::uint64_t offsets_start = out_.size();
  for (const Group& g : groups) {
    std::string c;
    u8(c, g.op);
    le<std::uint64_t>(c, g.start);
    le<std::uint64_t>(c, g.length);
    record(out_, kSummaryOffset, c);
  }
  // The Footer; its CRC covers the summary, the offsets and the footer up to the CRC.
  u8(out_, kFooter);
  le<std::uint64_t>(out_, 20);
  le<std::uint64_t>(out_, summary_start);
  le<std::uint64_t>(out_, offsets_start);
  le<std::uint32_t>(out_, crc32(out_.substr(summary_start)));
  out_.append(kMagic, 8);
  return std::move(out_);
}

}  // namespace formation::detail::mcap
