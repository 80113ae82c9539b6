#include "shipland/mcap/mcap.hpp"

#include <fmt/format.h>
#include <lz4frame.h>
#include <zstd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <iterator>

namespace shipland::mcap {

namespace {

constexpr std::array<std::uint8_t, 8> kMagic = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
enum Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

const std::array<std::uint32_t, 256>& CrcTable() {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1U) != 0 ? 0xEDB88320U ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  return table;
}

// Little-endian serialisation of MCAP's field types into a growing buffer.
struct Out {
  std::vector<std::uint8_t> b;
  template <typename T>
  void Int(T v) {
    for (std::size_t i = 0; i < sizeof(T); ++i)
      b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void Bytes(const void* p, std::size_t n) {
    const auto* c = static_cast<const std::uint8_t*>(p);
    b.insert(b.end(), c, c + n);
  }
  void Str(const std::string& s) {
    Int(static_cast<std::uint32_t>(s.size()));
    Bytes(s.data(), s.size());
  }
  void StrMap(const std::map<std::string, std::string>& m) {
    Out body;
    for (const auto& [k, v] : m) {
      body.Str(k);
      body.Str(v);
    }
    Int(static_cast<std::uint32_t>(body.b.size()));
    Bytes(body.b.data(), body.b.size());
  }
  void IdMap(const std::map<std::uint16_t, std::uint64_t>& m) {
    Int(static_cast<std::uint32_t>(m.size() * 10));
    for (const auto& [k, v] : m) {
      Int(k);
      Int(v);
    }
  }
};

// A record: opcode, content length, content.
std::vector<std::uint8_t> Record(std::uint8_t op, const Out& content) {
  Out r;
  r.Int(op);
  r.Int(static_cast<std::uint64_t>(content.b.size()));
  r.Bytes(content.b.data(), content.b.size());
  return std::move(r.b);
}

std::vector<std::uint8_t> Compress(Compression c, const std::vector<std::uint8_t>& in) {
  std::vector<std::uint8_t> out;
  if (c == Compression::kZstd) {
    out.resize(ZSTD_compressBound(in.size()));
    const std::size_t n = ZSTD_compress(out.data(), out.size(), in.data(), in.size(), 3);
    if (ZSTD_isError(n) != 0) throw McapError(fmt::format("zstd: {}", ZSTD_getErrorName(n)));
    out.resize(n);
  } else if (c == Compression::kLz4) {
    out.resize(LZ4F_compressFrameBound(in.size(), nullptr));
    const std::size_t n = LZ4F_compressFrame(out.data(), out.size(), in.data(), in.size(), nullptr);
    if (LZ4F_isError(n) != 0) throw McapError(fmt::format("lz4: {}", LZ4F_getErrorName(n)));
    out.resize(n);
  } else {
    out = in;
  }
  return out;
}

}  // namespace

std::string ToString(Compression c) {
  switch (c) {
    case Compression::kZstd:
      return "zstd";
    case Compression::kLz4:
      return "lz4";
    case Compression::kNone:
      break;
  }
  return "none";
}

Compression CompressionFromString(const std::string& s) {
  if (s == "zstd") return Compression::kZstd;
  if (s == "lz4") return Compression::kLz4;
  if (s == "none" || s.empty()) return Compression::kNone;
  throw McapError(fmt::format("MCAP compression '{}': allowed are zstd, lz4, none", s));
}

std::uint32_t Crc32(const void* data, std::size_t n, std::uint32_t crc) {
  const auto& t = CrcTable();
  const auto* p = static_cast<const std::uint8_t*>(data);
  std::uint32_t c = crc ^ 0xFFFFFFFFU;
  for (std::size_t i = 0; i < n; ++i) c = t[(c ^ p[i]) & 0xFFU] ^ (c >> 8);
  return c ^ 0xFFFFFFFFU;
}

Writer::Writer(const std::string& path, WriterOptions options)
    : path_(path), options_(std::move(options)) {
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) {
    throw McapError(fmt::format("{}: cannot be written: {}", path, std::strerror(errno)));
  }
  Emit(std::vector<std::uint8_t>(kMagic.begin(), kMagic.end()));
  Out header;
  header.Str(options_.profile);
  header.Str(options_.library);
  Emit(Record(kHeader, header));
}

Writer::~Writer() {
  if (file_ == nullptr) return;
  try {
    if (!closed_) FlushChunk();  // a writer torn down by an error keeps what it had
  } catch (const std::exception&) {
  }
  std::fclose(file_);
}

void Writer::Emit(const std::vector<std::uint8_t>& bytes) {
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
    throw McapError(fmt::format("{}: write failed: {}", path_, std::strerror(errno)));
  }
  if (in_summary_) {
    summary_crc_ = Crc32(bytes.data(), bytes.size(), summary_crc_);
  } else {
    data_crc_ = Crc32(bytes.data(), bytes.size(), data_crc_);
  }
  offset_ += bytes.size();
}

std::uint16_t Writer::AddSchema(const std::string& name, const std::string& encoding,
                                const std::string& data) {
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);
  Out s;
  s.Int(id);
  s.Str(name);
  s.Str(encoding);
  s.Str(data);  // uint32 length-prefixed bytes
  schemas_.push_back({id, Record(kSchema, s)});
  Emit(schemas_.back().record);
  return id;
}

std::uint16_t Writer::AddChannel(std::uint16_t schema_id, const std::string& topic,
                                 const std::string& message_encoding,
                                 const std::map<std::string, std::string>& metadata) {
  const auto id = static_cast<std::uint16_t>(channels_.size() + 1);
  Out c;
  c.Int(id);
  c.Int(schema_id);
  c.Str(topic);
  c.Str(message_encoding);
  c.StrMap(metadata);
  channels_.push_back({id, Record(kChannel, c)});
  Emit(channels_.back().record);
  stats_.per_channel[id] = 0;
  return id;
}

void Writer::AddMetadata(const std::string& name,
                         const std::map<std::string, std::string>& values) {
  Out m;
  m.Str(name);
  m.StrMap(values);
  const auto record = Record(kMetadata, m);
  Out index;
  index.Int(offset_);
  index.Int(static_cast<std::uint64_t>(record.size()));
  index.Str(name);
  metadata_index_.emplace_back(offset_, Record(kMetadataIndex, index));
  Emit(record);
}

void Writer::Write(std::uint16_t channel, std::uint32_t sequence, std::uint64_t log_time,
                   std::uint64_t publish_time, const void* data, std::size_t size) {
  if (channel == 0 || channel > channels_.size()) {
    throw McapError(fmt::format("{}: message on channel {}, which was not added", path_, channel));
  }
  if (chunk_index_.empty()) chunk_start_ = chunk_end_ = log_time;
  chunk_start_ = std::min(chunk_start_, log_time);
  chunk_end_ = std::max(chunk_end_, log_time);
  chunk_index_[channel].emplace_back(log_time, chunk_.size());
  Out m;
  m.Int(kMessage);
  m.Int(static_cast<std::uint64_t>(2 + 4 + 8 + 8 + size));
  m.Int(channel);
  m.Int(sequence);
  m.Int(log_time);
  m.Int(publish_time);
  m.Bytes(data, size);
  chunk_.insert(chunk_.end(), m.b.begin(), m.b.end());
  if (stats_.messages == 0) first_time_ = last_time_ = log_time;
  first_time_ = std::min(first_time_, log_time);
  last_time_ = std::max(last_time_, log_time);
  ++stats_.messages;
  ++stats_.per_channel[channel];
  if (chunk_.size() >= options_.chunk_bytes) FlushChunk();
}

void Writer::FlushChunk() {
  if (chunk_index_.empty()) return;
  const std::vector<std::uint8_t> records = Compress(options_.compression, chunk_);
  Out c;
  c.Int(chunk_start_);
  c.Int(chunk_end_);
  c.Int(static_cast<std::uint64_t>(chunk_.size()));
  c.Int(Crc32(chunk_.data(), chunk_.size()));
  c.Str(options_.compression == Compression::kNone ? "" : ToString(options_.compression));
  c.Int(static_cast<std::uint64_t>(records.size()));
  c.Bytes(records.data(), records.size());
  ChunkIndex index;
  index.start = chunk_start_;
  index.end = chunk_end_;
  index.offset = offset_;
  index.compressed = records.size();
  index.uncompressed = chunk_.size();
  const auto chunk = Record(kChunk, c);
  index.length = chunk.size();
  Out indexes;  // the chunk and its message indexes go to the file in one write
  indexes.Bytes(chunk.data(), chunk.size());
  for (auto& [channel, entries] : chunk_index_) {
    std::stable_sort(entries.begin(), entries.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    Out mi;
    mi.Int(channel);
    mi.Int(static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [t, at] : entries) {
      mi.Int(t);
      mi.Int(at);
    }
    index.index_offsets[channel] = offset_ + indexes.b.size();
    const auto r = Record(kMessageIndex, mi);
    indexes.Bytes(r.data(), r.size());
  }
  index.index_length = indexes.b.size() - chunk.size();
  Emit(indexes.b);
  if (std::fflush(file_) != 0) {
    throw McapError(fmt::format("{}: write failed: {}", path_, std::strerror(errno)));
  }
  chunk_indexes_.push_back(std::move(index));
  ++stats_.chunks;
  chunk_.clear();
  chunk_index_.clear();
}

void Writer::EmitSummary() {
  const std::uint64_t summary_start = offset_;
  in_summary_ = true;
  std::vector<std::tuple<std::uint8_t, std::uint64_t, std::uint64_t>> groups;
  auto group = [&](std::uint8_t op, const std::vector<std::vector<std::uint8_t>>& records) {
    if (records.empty()) return;
    const std::uint64_t start = offset_;
    for (const auto& r : records) Emit(r);
    groups.emplace_back(op, start, offset_ - start);
  };
  std::vector<std::vector<std::uint8_t>> records;
  for (const auto& s : schemas_) records.push_back(s.record);
  group(kSchema, records);
  records.clear();
  for (const auto& c : channels_) records.push_back(c.record);
  group(kChannel, records);
  Out st;
  st.Int(stats_.messages);
  st.Int(static_cast<std::uint16_t>(schemas_.size()));
  st.Int(static_cast<std::uint32_t>(channels_.size()));
  st.Int(std::uint32_t{0});  // attachments
  st.Int(static_cast<std::uint32_t>(metadata_index_.size()));
  st.Int(static_cast<std::uint32_t>(chunk_indexes_.size()));
  st.Int(first_time_);
  st.Int(last_time_);
  st.IdMap(stats_.per_channel);
  group(kStatistics, {Record(kStatistics, st)});
  records.clear();
  for (const auto& i : chunk_indexes_) {
    Out ci;
    ci.Int(i.start);
    ci.Int(i.end);
    ci.Int(i.offset);
    ci.Int(i.length);
    ci.IdMap(i.index_offsets);
    ci.Int(i.index_length);
    ci.Str(options_.compression == Compression::kNone ? "" : ToString(options_.compression));
    ci.Int(i.compressed);
    ci.Int(i.uncompressed);
    records.push_back(Record(kChunkIndex, ci));
  }
  group(kChunkIndex, records);
  records.clear();
  for (const auto& [at, r] : metadata_index_) records.push_back(r);
  group(kMetadataIndex, records);
  const std::uint64_t offsets_start = offset_;
  for (const auto& [op, start, length] : groups) {
    Out so;
    so.Int(op);
    so.Int(start);
    so.Int(length);
    Emit(Record(kSummaryOffset, so));
  }
  // The summary CRC runs from the summary's start through the footer's offsets.
  Out footer;
  footer.Int(kFooter);
  footer.Int(std::uint64_t{20});
  footer.Int(summary_start);
  footer.Int(offsets_start);
  const std::uint32_t crc = Crc32(footer.b.data(), footer.b.size(), summary_crc_);
  footer.Int(crc);
  Emit(footer.b);
  Emit(std::vector<std::uint8_t>(kMagic.begin(), kMagic.end()));
}

void Writer::Close() {
  if (closed_) return;
  FlushChunk();
  Out end;
  end.Int(data_crc_);
  Emit(Record(kDataEnd, end));
  EmitSummary();
  closed_ = true;
  stats_.bytes = offset_;
  const int rc = std::fclose(file_);
  file_ = nullptr;
  if (rc != 0) throw McapError(fmt::format("{}: close failed: {}", path_, std::strerror(errno)));
}

}  // namespace shipland::mcap
