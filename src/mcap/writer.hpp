#pragma once
// An MCAP file (format version 0) written into memory: Magic, Header, Schema and Channel
// records before their first message, messages in zstd chunks of about 1 MiB each
// followed by their MessageIndex records, DataEnd with the data section's CRC, a summary
// section (Schemas, Channels, Statistics, ChunkIndexes), SummaryOffsets, the Footer with
// the summary's CRC, and the closing magic. Fixed rules (zstd level 3, a chunk closed
// after the message that takes it to 1 MiB), so the same messages give the same bytes.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace formation::detail::mcap {

class Writer {
 public:
  /// `library`: the Header's library field ("formation 0.2.0").
  explicit Writer(const std::string& library);
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Room for a file of about `bytes` (it grows past it as needed).
  void reserve(std::size_t bytes) { out_.reserve(bytes); }
  /// A schema (its id, from 1); `encoding` "jsonschema".
  std::uint16_t schema(const std::string& name, const std::string& encoding, const std::string& data);
  /// A channel on `topic` (its id, from 0) with messages in `encoding` ("json").
  std::uint16_t channel(std::uint16_t schema, const std::string& topic, const std::string& encoding);
  /// One message at log_time = publish_time = `time` (ns), in time order.
  void message(std::uint16_t channel, std::uint64_t time, const std::string& data);
  /// The whole file, once: the last chunk, DataEnd, the summary, the footer.
  std::string finish();

 private:
  struct SchemaRec {
    std::uint16_t id;
    std::string name, encoding, data;
  };
  struct ChannelRec {
    std::uint16_t id, schema;
    std::string topic, encoding;
  };
  struct ChunkIndex {
    std::uint64_t start, end, offset, length, index_length, compressed, uncompressed;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
  };
  void close_chunk();

  std::string out_;                     // the file so far
  std::vector<SchemaRec> schemas_;
  std::vector<ChannelRec> channels_;
  std::vector<char> schema_written_, channel_written_;  // in the current chunk
  std::string chunk_;                   // the open chunk's records, uncompressed
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;  // channel: (time, offset)
  std::vector<ChunkIndex> chunks_;
  std::map<std::uint16_t, std::uint32_t> sequence_;
  std::map<std::uint16_t, std::uint64_t> counts_;
  std::uint64_t messages_ = 0, first_ = 0, last_ = 0;
  void* zstd_ = nullptr;  // a ZSTD_CCtx, kept from chunk to chunk
};

/// The CRC-32 (IEEE 802.3, as zlib and MCAP compute it) of `bytes`.
std::uint32_t crc32(const std::string& bytes, std::uint32_t crc = 0);

}  // namespace formation::detail::mcap
