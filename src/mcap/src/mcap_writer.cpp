#include "mcap/mcap_writer.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <zlib.h>
#include <zstd.h>

namespace mcap {

namespace {

constexpr char kMagic[] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};
enum Op : std::uint8_t {
  kHeader = 0x01, kFooter = 0x02, kSchema = 0x03, kChannel = 0x04, kMessage = 0x05, kChunk = 0x06,
  kMessageIndex = 0x07, kChunkIndex = 0x08, kStatistics = 0x0B, kSummaryOffset = 0x0E, kDataEnd = 0x0F,
};

// Little-endian serialization (the spec's "Serialization" section).
template <class T>
void le(std::string& out, T v) {
  for (std::size_t i = 0; i < sizeof(T); ++i) out += static_cast<char>((static_cast<std::uint64_t>(v) >> (8 * i)) & 0xff);
}
void str(std::string& out, std::string_view s) {
  le<std::uint32_t>(out, static_cast<std::uint32_t>(s.size()));
  out += s;
}
// <opcode><uint64 length><content>
std::string record(Op op, const std::string& content) {
  std::string r;
  r += static_cast<char>(op);
  le<std::uint64_t>(r, content.size());
  r += content;
  return r;
}
std::uint32_t crc32_of(std::string_view bytes, std::uint32_t crc = 0) {
  return static_cast<std::uint32_t>(::crc32(crc, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(bytes.size())));
}

}  // namespace

Writer::Writer(const std::filesystem::path& path, std::string library, std::size_t chunk_bytes)
    : path_(path), chunk_bytes_(chunk_bytes) {
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) throw std::runtime_error(path.string() + ": cannot create (" + std::strerror(errno) + ")");
  std::string header;
  str(header, "");  // profile: none of the well-known ones
  str(header, library);
  put(std::string(kMagic, sizeof kMagic) + record(kHeader, header));
}

Writer::~Writer() {
  if (file_) std::fclose(file_);
}

void Writer::put(const std::string& bytes) {
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) failed_ = true;
  offset_ += bytes.size();
}

std::uint16_t Writer::add_schema(std::string_view name, std::string_view encoding, std::string_view data) {
  const auto id = static_cast<std::uint16_t>(schema_records_.size() + 1);  // 0 means no schema
  std::string s;
  le<std::uint16_t>(s, id);
  str(s, name);
  str(s, encoding);
  str(s, data);
  schema_records_.push_back(record(kSchema, s));
  chunk_ += schema_records_.back();
  return id;
}

std::uint16_t Writer::add_channel(std::uint16_t schema, std::string_view topic, std::string_view message_encoding,
                                  const std::map<std::string, std::string>& metadata) {
  if (schema > schema_records_.size()) throw std::invalid_argument("mcap::Writer: no schema " + std::to_string(schema));
  const auto id = static_cast<std::uint16_t>(channel_records_.size() + 1);
  std::string c;
  le<std::uint16_t>(c, id);
  le<std::uint16_t>(c, schema);
  str(c, topic);
  str(c, message_encoding);
  std::string map;
  for (const auto& [k, v] : metadata) {
    str(map, k);
    str(map, v);
  }
  str(c, map);
  channel_records_.push_back(record(kChannel, c));
  chunk_ += channel_records_.back();
  sequences_.push_back(0);
  channel_counts_.push_back(0);
  return id;
}

void Writer::write(std::uint16_t channel, std::uint64_t log_time_ns, std::string_view data) {
  if (channel == 0 || channel > channel_records_.size()) {
    throw std::invalid_argument("mcap::Writer: no channel " + std::to_string(channel));
  }
  std::string m;
  le<std::uint16_t>(m, channel);
  le<std::uint32_t>(m, sequences_[channel - 1]++);
  le<std::uint64_t>(m, log_time_ns);
  le<std::uint64_t>(m, log_time_ns);
  m += data;
  chunk_index_[channel].emplace_back(log_time_ns, chunk_.size());
  chunk_ += record(kMessage, m);
  if (!chunk_has_messages_) chunk_start_ = chunk_end_ = log_time_ns;
  chunk_start_ = std::min(chunk_start_, log_time_ns);
  chunk_end_ = std::max(chunk_end_, log_time_ns);
  if (message_count_ == 0) start_time_ = end_time_ = log_time_ns;
  start_time_ = std::min(start_time_, log_time_ns);
  end_time_ = std::max(end_time_, log_time_ns);
  chunk_has_messages_ = true;
  ++message_count_;
  ++channel_counts_[channel - 1];
  if (chunk_.size() >= chunk_bytes_) flush_chunk();
}

void Writer::flush_chunk() {
  if (chunk_.empty()) return;
  std::string compressed(ZSTD_compressBound(chunk_.size()), '\0');
  const std::size_t n = ZSTD_compress(compressed.data(), compressed.size(), chunk_.data(), chunk_.size(), 3);
  if (ZSTD_isError(n)) throw std::runtime_error(path_.string() + ": zstd failed: " + ZSTD_getErrorName(n));
  compressed.resize(n);
  ChunkIndex ci{};
  ci.start_time = chunk_has_messages_ ? chunk_start_ : 0;
  ci.end_time = chunk_has_messages_ ? chunk_end_ : 0;
  ci.offset = offset_;
  ci.compressed = compressed.size();
  ci.uncompressed = chunk_.size();
  std::string c;
  le<std::uint64_t>(c, ci.start_time);
  le<std::uint64_t>(c, ci.end_time);
  le<std::uint64_t>(c, chunk_.size());
  le<std::uint32_t>(c, crc32_of(chunk_));
  str(c, "zstd");
  le<std::uint64_t>(c, compressed.size());
  c += compressed;
  const std::string chunk = record(kChunk, c);
  ci.length = chunk.size();
  put(chunk);
  const std::uint64_t index_start = offset_;
  for (const auto& [channel, entries] : chunk_index_) {
    std::string mi;
    le<std::uint16_t>(mi, channel);
    le<std::uint32_t>(mi, static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [time, at] : entries) {
      le<std::uint64_t>(mi, time);
      le<std::uint64_t>(mi, at);
    }
    ci.index_offsets[channel] = offset_;
    put(record(kMessageIndex, mi));
  }
  ci.index_length = offset_ - index_start;
  chunks_.push_back(std::move(ci));
  chunk_.clear();
  chunk_index_.clear();
  chunk_has_messages_ = false;
}

void Writer::close() {
  if (!file_) throw std::logic_error("mcap::Writer: closed twice");
  flush_chunk();
  std::string data_end;
  le<std::uint32_t>(data_end, 0);  // no data section CRC
  put(record(kDataEnd, data_end));

  // the summary section, grouped by opcode, and where each group is
  const std::uint64_t summary_start = offset_;
  std::string summary;
  struct Group {
    Op op;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  const auto group = [&](Op op, const std::vector<std::string>& records) {
    if (records.empty()) return;
    const std::uint64_t start = summary_start + summary.size();
    for (const std::string& r : records) summary += r;
    groups.push_back({op, start, summary_start + summary.size() - start});
  };
  group(kSchema, schema_records_);
  group(kChannel, channel_records_);
  std::string stats;
  le<std::uint64_t>(stats, message_count_);
  le<std::uint16_t>(stats, static_cast<std::uint16_t>(schema_records_.size()));
  le<std::uint32_t>(stats, static_cast<std::uint32_t>(channel_records_.size()));
  le<std::uint32_t>(stats, 0);  // attachments
  le<std::uint32_t>(stats, 0);  // metadata
  le<std::uint32_t>(stats, static_cast<std::uint32_t>(chunks_.size()));
  le<std::uint64_t>(stats, message_count_ ? start_time_ : 0);
  le<std::uint64_t>(stats, message_count_ ? end_time_ : 0);
  std::string counts;
  for (std::size_t i = 0; i < channel_counts_.size(); ++i) {
    le<std::uint16_t>(counts, static_cast<std::uint16_t>(i + 1));
    le<std::uint64_t>(counts, channel_counts_[i]);
  }
  str(stats, counts);
  group(kStatistics, {record(kStatistics, stats)});
  std::vector<std::string> chunk_indexes;
  for (const ChunkIndex& ci : chunks_) {
    std::string r;
    le<std::uint64_t>(r, ci.start_time);
    le<std::uint64_t>(r, ci.end_time);
    le<std::uint64_t>(r, ci.offset);
    le<std::uint64_t>(r, ci.length);
    std::string offsets;
    for (const auto& [channel, at] : ci.index_offsets) {
      le<std::uint16_t>(offsets, channel);
      le<std::uint64_t>(offsets, at);
    }
    str(r, offsets);
    le<std::uint64_t>(r, ci.index_length);
    str(r, "zstd");
    le<std::uint64_t>(r, ci.compressed);
    le<std::uint64_t>(r, ci.uncompressed);
    chunk_indexes.push_back(record(kChunkIndex, r));
  }
  group(kChunkIndex, chunk_indexes);

  const std::uint64_t summary_offset_start = summary_start + summary.size();
  std::string offsets;
  for (const Group& g : groups) {
    std::string so;
    so += static_cast<char>(g.op);
    le<std::uint64_t>(so, g.start);
    le<std::uint64_t>(so, g.length);
    offsets += record(kSummaryOffset, so);
  }
  // the footer's CRC covers the summary, the summary offsets and the footer up to the CRC
  std::string footer;
  footer += static_cast<char>(kFooter);
  le<std::uint64_t>(footer, 20);
  le<std::uint64_t>(footer, summary.empty() ? 0 : summary_start);
  le<std::uint64_t>(footer, offsets.empty() ? 0 : summary_offset_start);
  const std::uint32_t crc = crc32_of(footer, crc32_of(offsets, crc32_of(summary)));
  le<std::uint32_t>(footer, crc);
  put(summary + offsets + footer + std::string(kMagic, sizeof kMagic));

  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (failed_ || !closed) throw std::runtime_error(path_.string() + ": cannot write the file (" + std::strerror(errno) + ")");
}

}  // namespace mcap
