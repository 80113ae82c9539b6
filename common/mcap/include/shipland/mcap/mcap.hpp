// MCAP (mcap.dev/spec, major version 0), written and read by shipland itself: the container
// that Foxglove, Lichtblick, PlotJuggler and `ros2 bag` open. The writer puts schemas and
// channels in the data section as they are added, messages into chunks (zstd, lz4 or none) each
// followed by its message indexes and written out whole, and on Close the summary (schemas,
// channels, statistics, chunk and metadata indexes), the summary offsets and the footer. A
// writer killed before Close leaves every chunk it had written readable by a streaming reader.
#pragma once

#include <cstdint>
#include <cstdio>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace shipland::mcap {

class McapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Compression { kNone, kZstd, kLz4 };
// "zstd", "lz4", "none" (in a chunk record the empty string).
std::string ToString(Compression c);
// Throws McapError naming what is allowed.
Compression CompressionFromString(const std::string& s);

// CRC-32 (ISO-HDLC, as MCAP and zlib use it), continued from crc (0 to begin).
std::uint32_t Crc32(const void* data, std::size_t n, std::uint32_t crc = 0);

struct WriterOptions {
  Compression compression = Compression::kZstd;
  std::size_t chunk_bytes = 1 << 20;  // a chunk closes once its records are this large
  std::string profile;                // Header.profile: "" or "ros2"
  std::string library = "shipland";
};

struct WriteStats {
  std::uint64_t messages = 0, chunks = 0, bytes = 0;
  std::map<std::uint16_t, std::uint64_t> per_channel;
};

class Writer {
 public:
  // Creates (replaces) path and writes the magic and the header. Throws McapError.
  Writer(const std::string& path, WriterOptions options);
  ~Writer();  // closes the file without a summary unless Close() was called
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Each returns its id (from 1), written to the data section at once.
  std::uint16_t AddSchema(const std::string& name, const std::string& encoding,
                          const std::string& data);
  std::uint16_t AddChannel(std::uint16_t schema_id, const std::string& topic,
                           const std::string& message_encoding,
                           const std::map<std::string, std::string>& metadata = {});
  void AddMetadata(const std::string& name, const std::map<std::string, std::string>& values);
  // Times in ns (MCAP Timestamp); data as it is to be decoded by the channel's schema.
  void Write(std::uint16_t channel, std::uint32_t sequence, std::uint64_t log_time,
             std::uint64_t publish_time, const void* data, std::size_t size);
  // Writes the open chunk (if it has a message) and its indexes, and hands them to the
  // kernel: what a SIGKILL cannot take back.
  void FlushChunk();
  // Last chunk, data end, summary, summary offsets, footer, magic; then closes the file.
  void Close();

  const WriteStats& stats() const { return stats_; }

 private:
  struct Entry {
    std::uint16_t id;
    std::vector<std::uint8_t> record;  // the whole record, opcode and length included
  };
  struct ChunkIndex {
    std::uint64_t start = 0, end = 0, offset = 0, length = 0, index_length = 0;
    std::uint64_t compressed = 0, uncompressed = 0;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
  };
  void Emit(const std::vector<std::uint8_t>& bytes);
  void EmitSummary();

  std::FILE* file_ = nullptr;
  std::string path_;
  WriterOptions options_;
  std::uint64_t offset_ = 0;
  std::uint32_t data_crc_ = 0;  // of every byte before the data end record
  bool in_summary_ = false;
  std::uint32_t summary_crc_ = 0;  // of every byte from the summary's start
  std::vector<Entry> schemas_, channels_;
  std::vector<std::pair<std::uint64_t, std::vector<std::uint8_t>>> metadata_index_;
  std::vector<std::uint8_t> chunk_;  // the open chunk's records, uncompressed
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::vector<ChunkIndex> chunk_indexes_;
  std::uint64_t first_time_ = 0, last_time_ = 0;
  WriteStats stats_;
  bool closed_ = false;
};

// Reading: what a replay needs (every message of a topic in log-time order), from any valid
// MCAP file, chunked or not, compressed with zstd or lz4, with or without a summary. A file
// cut short (a writer killed) is read up to its last whole record.
struct Schema {
  std::uint16_t id = 0;
  std::string name, encoding, data;
};
struct Channel {
  std::uint16_t id = 0, schema_id = 0;
  std::string topic, message_encoding;
  std::map<std::string, std::string> metadata;
};
struct Message {
  std::uint16_t channel = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0, publish_time = 0;
  std::vector<std::uint8_t> data;
};

struct ReadResult {
  std::map<std::uint16_t, Schema> schemas;
  std::map<std::uint16_t, Channel> channels;
  std::map<std::uint16_t, std::uint64_t> counts;  // messages per channel
  std::vector<Message> messages;                  // of the channels asked for, log-time order
  bool complete = false;                          // footer and trailing magic were read
};

// Reads path; keep(channel) says which channels' messages to keep (all when empty). Throws
// McapError naming the file and the offset of what is malformed: not MCAP, a record that
// overruns the file in its middle, a chunk whose CRC or decompression fails.
ReadResult Read(const std::string& path, const std::function<bool(const Channel&)>& keep = nullptr);
// The same of a file's bytes (name in messages).
ReadResult ReadBytes(const std::vector<std::uint8_t>& bytes, const std::string& name,
                     const std::function<bool(const Channel&)>& keep = nullptr);

}  // namespace shipland::mcap
