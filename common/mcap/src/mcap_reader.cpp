// Reading an MCAP file front to back (the data section), for replays: what the writer in
// mcap.cpp writes, and what `ros2 bag record` and other writers do.
#include <fmt/format.h>
#include <lz4frame.h>
#include <zstd.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>

#include "shipland/mcap/mcap.hpp"

namespace shipland::mcap {

namespace {

constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
constexpr std::uint64_t kMaxChunkBytes = std::uint64_t{1} << 30;

// Little-endian fields out of a span, each read checked against its end.
class In {
 public:
  In(const std::uint8_t* p, std::size_t n, std::string where)
      : p_(p), n_(n), where_(std::move(where)) {}
  template <typename T>
  T Int() {
    Need(sizeof(T));
    T v = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) v |= static_cast<T>(T{p_[at_ + i]} << (8 * i));
    at_ += sizeof(T);
    return v;
  }
  std::string Str() {
    const auto n = Int<std::uint32_t>();
    Need(n);
    std::string s(reinterpret_cast<const char*>(p_ + at_), n);
    at_ += n;
    return s;
  }
  std::map<std::string, std::string> StrMap() {
    const auto n = Int<std::uint32_t>();
    Need(n);
    In body(p_ + at_, n, where_);
    at_ += n;
    std::map<std::string, std::string> m;
    while (body.Left() > 0) {
      std::string k = body.Str();
      m[k] = body.Str();
    }
    return m;
  }
  const std::uint8_t* Here() const { return p_ + at_; }
  std::size_t Left() const { return n_ - at_; }
  void Skip(std::size_t n) {
    Need(n);
    at_ += n;
  }

 private:
  void Need(std::size_t k) const {
    if (k > n_ - at_) {
      throw McapError(fmt::format("{}: a field of {} bytes runs past its record ({} left)", where_,
                                  k, n_ - at_));
    }
  }
  const std::uint8_t* p_;
  std::size_t n_, at_ = 0;
  std::string where_;
};

std::vector<std::uint8_t> Decompress(const std::string& how, const std::uint8_t* p, std::size_t n,
                                     std::uint64_t size, const std::string& where) {
  if (size > kMaxChunkBytes) {
    throw McapError(fmt::format("{}: a chunk of {} bytes uncompressed (at most {} are read)", where,
                                size, kMaxChunkBytes));
  }
  // A size the compressed bytes cannot hold is refused before its memory is taken (a hostile
  // chunk claiming a gigabyte): lz4 expands at most about 255-fold, and a zstd frame says its size.
  if (how == "lz4" && size > 255 * std::uint64_t{n} + 1024) {
    throw McapError(fmt::format("{}: an lz4 chunk of {} bytes cannot hold {}", where, n, size));
  }
  if (how == "zstd") {
    const unsigned long long said = ZSTD_getFrameContentSize(p, n);
    if (said == ZSTD_CONTENTSIZE_ERROR) {
      throw McapError(fmt::format("{}: a chunk said to be zstd is not a zstd frame", where));
    }
    if (said != ZSTD_CONTENTSIZE_UNKNOWN && said != size) {
      throw McapError(
          fmt::format("{}: the zstd chunk says {} bytes, its record {}", where, said, size));
    }
  }
  std::vector<std::uint8_t> out(static_cast<std::size_t>(size));
  if (how.empty()) {
    if (n != size) throw McapError(fmt::format("{}: chunk size {} != {}", where, n, size));
    std::copy(p, p + n, out.begin());
  } else if (how == "zstd") {
    const std::size_t got = ZSTD_decompress(out.data(), out.size(), p, n);
    if (ZSTD_isError(got) != 0 || got != size) {
      throw McapError(
          fmt::format("{}: the zstd chunk does not decompress to its {} bytes{}", where, size,
                      ZSTD_isError(got) != 0 ? std::string(": ") + ZSTD_getErrorName(got) : ""));
    }
  } else if (how == "lz4") {
    LZ4F_dctx* ctx = nullptr;
    LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION);
    std::unique_ptr<LZ4F_dctx, decltype(&LZ4F_freeDecompressionContext)> hold(
        ctx, LZ4F_freeDecompressionContext);
    std::size_t in_at = 0, out_at = 0;
    while (in_at < n) {
      std::size_t src = n - in_at, dst = out.size() - out_at;
      const std::size_t r =
          LZ4F_decompress(ctx, out.data() + out_at, &dst, p + in_at, &src, nullptr);
      if (LZ4F_isError(r) != 0) {
        throw McapError(fmt::format("{}: lz4: {}", where, LZ4F_getErrorName(r)));
      }
      in_at += src;
      out_at += dst;
      if (r == 0) break;
      if (src == 0 && dst == 0) break;
    }
    if (out_at != size) {
      throw McapError(
          fmt::format("{}: the lz4 chunk gives {} bytes, not its {}", where, out_at, size));
    }
  } else {
    throw McapError(
        fmt::format("{}: chunk compression '{}' (shipland reads zstd, lz4, none)", where, how));
  }
  return out;
}

class FileReader {
 public:
  FileReader(const std::string& path, const std::function<bool(const Channel&)>& keep)
      : path_(path), keep_(keep) {}

  ReadResult Run(const std::vector<std::uint8_t>& bytes) {
    if (bytes.size() < 8 || !std::equal(kMagic, kMagic + 8, bytes.begin())) {
      throw McapError(fmt::format("{}: not an MCAP file (no MCAP magic at its start)", path_));
    }
    std::size_t at = 8;
    bool data_end = false;
    while (!data_end && bytes.size() - at >= 9) {
      In head(bytes.data() + at, 9, Where(at));
      const auto op = head.Int<std::uint8_t>();
      const auto len = head.Int<std::uint64_t>();
      if (len > bytes.size() - at - 9) break;  // cut short: the records before it stand
      Records(op, bytes.data() + at + 9, static_cast<std::size_t>(len), at, false);
      data_end = op == 0x0F;
      at += 9 + static_cast<std::size_t>(len);
    }
    result_.complete =
        data_end && bytes.size() >= 16 && std::equal(kMagic, kMagic + 8, bytes.end() - 8);
    std::stable_sort(result_.messages.begin(), result_.messages.end(),
                     [](const Message& a, const Message& b) { return a.log_time < b.log_time; });
    return std::move(result_);
  }

 private:
  std::string Where(std::size_t at) const { return fmt::format("{} at byte {}", path_, at); }

  void Records(std::uint8_t op, const std::uint8_t* p, std::size_t n, std::size_t at,
               bool in_chunk) {
    In r(p, n, Where(at));
    if (op == 0x03) {
      Schema s;
      s.id = r.Int<std::uint16_t>();
      s.name = r.Str();
      s.encoding = r.Str();
      s.data = r.Str();
      if (s.id != 0) result_.schemas[s.id] = std::move(s);
    } else if (op == 0x04) {
      Channel c;
      c.id = r.Int<std::uint16_t>();
      c.schema_id = r.Int<std::uint16_t>();
      c.topic = r.Str();
      c.message_encoding = r.Str();
      c.metadata = r.StrMap();
      kept_[c.id] = !keep_ || keep_(c);
      result_.channels[c.id] = std::move(c);
    } else if (op == 0x05) {
      Message m;
      m.channel = r.Int<std::uint16_t>();
      m.sequence = r.Int<std::uint32_t>();
      m.log_time = r.Int<std::uint64_t>();
      m.publish_time = r.Int<std::uint64_t>();
      if (result_.channels.count(m.channel) == 0) {
        throw McapError(
            fmt::format("{}: a message on channel {}, which no channel record before "
                        "it defines",
                        Where(at), m.channel));
      }
      ++result_.counts[m.channel];
      if (kept_[m.channel]) {
        m.data.assign(r.Here(), r.Here() + r.Left());
        result_.messages.push_back(std::move(m));
      }
    } else if (op == 0x06 && !in_chunk) {
      Chunk(r, at);
    }
    // Others (indexes, metadata, attachments, private records) say nothing a replay needs.
  }

  void Chunk(In& r, std::size_t at) {
    r.Int<std::uint64_t>();  // message start and end times
    r.Int<std::uint64_t>();
    const auto size = r.Int<std::uint64_t>();
    const auto crc = r.Int<std::uint32_t>();
    const std::string how = r.Str();
    const auto compressed = r.Int<std::uint64_t>();
    if (compressed > r.Left()) {
      throw McapError(fmt::format("{}: a chunk of {} bytes in a record of {}", Where(at),
                                  compressed, r.Left()));
    }
    const auto records =
        Decompress(how, r.Here(), static_cast<std::size_t>(compressed), size, Where(at));
    if (crc != 0 && Crc32(records.data(), records.size()) != crc) {
      throw McapError(fmt::format("{}: the chunk's CRC does not match its records", Where(at)));
    }
    In c(records.data(), records.size(), Where(at) + " (in its chunk)");
    while (c.Left() > 0) {
      const auto op = c.Int<std::uint8_t>();
      const auto len = c.Int<std::uint64_t>();
      if (len > c.Left()) {
        throw McapError(fmt::format("{} (in its chunk): a record of {} bytes with {} left",
                                    Where(at), len, c.Left()));
      }
      Records(op, c.Here(), static_cast<std::size_t>(len), at, true);
      c.Skip(static_cast<std::size_t>(len));
    }
  }

  std::string path_;
  std::function<bool(const Channel&)> keep_;
  std::map<std::uint16_t, bool> kept_;
  ReadResult result_;
};

}  // namespace

ReadResult Read(const std::string& path, const std::function<bool(const Channel&)>& keep) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw McapError(fmt::format("{}: cannot be read", path));
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(f)),
                                        std::istreambuf_iterator<char>());
  return FileReader(path, keep).Run(bytes);
}

ReadResult ReadBytes(const std::vector<std::uint8_t>& bytes, const std::string& name,
                     const std::function<bool(const Channel&)>& keep) {
  return FileReader(name, keep).Run(bytes);
}

}  // namespace shipland::mcap
