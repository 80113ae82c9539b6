// shipland's MCAP writer and reader (mcap/mcap.hpp): what one writes the other reads back
// in every compression, a file cut anywhere reads up to its last whole record, and a malformed
// one is refused naming where. (Independent readers check the same files in tests/mcap.)
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "shipland/mcap/mcap.hpp"

namespace mcap = shipland::mcap;

namespace {

struct Written {
  std::uint16_t channel;
  std::uint64_t log_time;
  std::vector<std::uint8_t> data;
};

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("shipland_mcap_test_" + name)).string();
}

// Three channels, messages of 1 to 300 bytes, log times a little out of order.
std::vector<Written> WriteFile(const std::string& path, mcap::Compression c) {
  mcap::WriterOptions o;
  o.compression = c;
  o.chunk_bytes = 4096;
  mcap::Writer w(path, o);
  const auto schema =
      w.AddSchema("test::Blob", "omgidl", "module test { struct Blob { octet b; }; };");
  std::vector<std::uint16_t> channels;
  for (const char* topic : {"a", "b", "c"}) channels.push_back(w.AddChannel(schema, topic, "cdr"));
  w.AddMetadata("about", {{"what", "a test"}});
  std::mt19937 rng(7);
  std::vector<Written> out;
  for (int i = 0; i < 3000; ++i) {
    Written m{channels[static_cast<std::size_t>(i % 3)],
              1000000000ULL + static_cast<std::uint64_t>(i) * 1000 + rng() % 1500,
              {}};
    m.data.resize(1 + rng() % 300);
    for (auto& b : m.data) b = static_cast<std::uint8_t>(rng());
    w.Write(m.channel, static_cast<std::uint32_t>(i), m.log_time, m.log_time, m.data.data(),
            m.data.size());
    out.push_back(std::move(m));
  }
  w.Close();
  EXPECT_EQ(w.stats().messages, 3000U);
  EXPECT_GT(w.stats().chunks, 10U);
  return out;
}

std::vector<std::uint8_t> Bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST(Mcap, Crc32IsTheStandardCheckValue) {
  const std::string check = "123456789";
  EXPECT_EQ(mcap::Crc32(check.data(), check.size()), 0xCBF43926U);
  // Continued in two parts, the same.
  EXPECT_EQ(mcap::Crc32(check.data() + 4, 5, mcap::Crc32(check.data(), 4)), 0xCBF43926U);
}

TEST(Mcap, WhatTheWriterWritesTheReaderReadsBackInEveryCompression) {
  for (const auto c :
       {mcap::Compression::kZstd, mcap::Compression::kLz4, mcap::Compression::kNone}) {
    SCOPED_TRACE(mcap::ToString(c));
    const std::string path = TempPath(mcap::ToString(c) + ".mcap");
    auto written = WriteFile(path, c);
    const auto r = mcap::Read(path);
    EXPECT_TRUE(r.complete);
    ASSERT_EQ(r.messages.size(), written.size());
    EXPECT_EQ(r.channels.size(), 3U);
    EXPECT_EQ(r.schemas.at(1).name, "test::Blob");
    EXPECT_EQ(r.counts.at(1), 1000U);
    std::stable_sort(written.begin(), written.end(),
                     [](const Written& a, const Written& b) { return a.log_time < b.log_time; });
    for (std::size_t i = 0; i < written.size(); ++i) {
      ASSERT_EQ(r.messages[i].log_time, written[i].log_time) << i;
      ASSERT_EQ(r.messages[i].channel, written[i].channel) << i;
      ASSERT_EQ(r.messages[i].data, written[i].data) << i;
    }
    // Only the channels asked for are kept; all are counted.
    const auto only_b = mcap::Read(path, [](const mcap::Channel& ch) { return ch.topic == "b"; });
    EXPECT_EQ(only_b.messages.size(), 1000U);
    EXPECT_EQ(only_b.counts.at(1), 1000U);
    std::filesystem::remove(path);
  }
}

TEST(Mcap, AFileCutAnywhereReadsUpToItsLastWholeRecord) {
  const std::string path = TempPath("cut_source.mcap");
  WriteFile(path, mcap::Compression::kZstd);
  const auto bytes = Bytes(path);
  std::size_t previous = 0;
  for (std::size_t cut = 8; cut < bytes.size(); cut += bytes.size() / 37) {
    const std::vector<std::uint8_t> part(bytes.begin(), bytes.begin() + static_cast<long>(cut));
    const auto r = mcap::ReadBytes(part, "cut.mcap");
    EXPECT_FALSE(r.complete) << cut;
    EXPECT_GE(r.messages.size(), previous) << cut;  // more of the file, never fewer messages
    previous = r.messages.size();
  }
  EXPECT_GT(previous, 2500U);
  std::filesystem::remove(path);
}

TEST(Mcap, AMalformedFileIsRefusedNamingWhere) {
  EXPECT_THROW(
      {
        try {
          mcap::ReadBytes({'t', ',', 'z', '\n'}, "text.mcap");
        } catch (const mcap::McapError& e) {
          EXPECT_NE(std::string(e.what()).find("text.mcap: not an MCAP file"), std::string::npos);
          throw;
        }
      },
      mcap::McapError);
  const std::string path = TempPath("flip.mcap");
  WriteFile(path, mcap::Compression::kNone);
  auto bytes = Bytes(path);
  bytes[bytes.size() / 3] ^= 0x5A;  // inside a chunk's records
  try {
    mcap::ReadBytes(bytes, "flip.mcap");
    ADD_FAILURE() << "a flipped byte was read";
  } catch (const mcap::McapError& e) {
    EXPECT_NE(std::string(e.what()).find("flip.mcap at byte "), std::string::npos) << e.what();
  }
  EXPECT_THROW(mcap::CompressionFromString("gzip"), mcap::McapError);
  std::filesystem::remove(path);
}
