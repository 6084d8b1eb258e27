#pragma once
// Writes an MCAP file (mcap.dev, format version 0):
//
//   <magic><Header><Chunk><Message Index>...<Data End><summary><summary offsets><Footer><magic>
//
// Schemas and channels are written into the chunk open when they are added, so that every
// message follows its channel; messages are grouped into zstd-compressed chunks of about
// `chunk_bytes`, each followed by one Message Index per channel in it. close() writes the summary
// section (the schemas, the channels, one Statistics record, the Chunk Indexes, each group of
// one opcode together), a Summary Offset per group and the Footer with the summary's CRC32.
//
//   mcap::Writer w(path);
//   const auto schema = w.add_schema("cera.Pose", "jsonschema", R"({"type":"object"})");
//   const auto channel = w.add_channel(schema, "/pose", "json");
//   w.write(channel, 1'000'000, R"({"x":1})");          // log time in ns
//   w.close();
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace mcap {

class Writer {
 public:
  // Creates `path` (truncating it). Throws std::runtime_error naming the file.
  explicit Writer(const std::filesystem::path& path, std::string library = "cera-cranium",
                  std::size_t chunk_bytes = 1u << 20);
  ~Writer();  // closes the file without a summary if close() was not called
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  std::uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view data);
  std::uint16_t add_channel(std::uint16_t schema, std::string_view topic, std::string_view message_encoding,
                            const std::map<std::string, std::string>& metadata = {});
  // Messages on a channel get sequence numbers 0, 1, ...; publish time is the log time.
  void write(std::uint16_t channel, std::uint64_t log_time_ns, std::string_view data);
  // The rest of the file. Throws std::runtime_error naming the file if a write failed.
  void close();

  std::uint64_t message_count() const { return message_count_; }

 private:
  struct ChunkIndex {
    std::uint64_t start_time, end_time, offset, length, index_length, compressed, uncompressed;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
  };
  void flush_chunk();
  void put(const std::string& bytes);  // to the file, at offset_

  std::filesystem::path path_;
  std::size_t chunk_bytes_;
  std::FILE* file_ = nullptr;
  bool failed_ = false;
  std::uint64_t offset_ = 0;
  std::vector<std::string> schema_records_, channel_records_;  // for the summary
  std::vector<std::uint32_t> sequences_;                      // per channel id - 1
  std::vector<std::uint64_t> channel_counts_;
  std::uint64_t message_count_ = 0;
  std::uint64_t start_time_ = 0, end_time_ = 0;
  // the open chunk
  std::string chunk_;
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  bool chunk_has_messages_ = false;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;  // channel -> (time, offset)
  std::vector<ChunkIndex> chunks_;
};

}  // namespace mcap
