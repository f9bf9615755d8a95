// The MCAP writer and reader without DDS: round trip over several chunks, a file cut off as a
// killed recorder leaves it, corrupt and foreign files, an unwritable path, CDR decoding.
#include <algorithm>
#include <filesystem>
#include <fstream>

#include <dds/ddsi/ddsi_cdrstream.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include "cdr_sample.hpp"
#include "delta/msg/messages.hpp"
#include "mcap_error.hpp"
#include "mcap_reader.hpp"
#include "mcap_summary.hpp"
#include "mcap_writer.hpp"

namespace delta::recording {
namespace {

namespace fs = std::filesystem;

fs::path TempFile(const std::string& name) {
  return fs::temp_directory_path() / ("delta_mcap_" + std::to_string(getpid()) + "_" + name + ".mcap");
}

std::vector<uint8_t> Payload(int i) { return {0x00, 0x01, 0x00, 0x00, static_cast<uint8_t>(i), 0x7f}; }

// Writes `n` messages alternating over two channels, with chunks of about 200 bytes.
void WriteSample(const fs::path& p, int n, bool close = true) {
  McapWriter w(p.string(), {.chunk_bytes = 200});
  const uint16_t s = w.AddSchema("delta::msg::MocapPose", "omgidl", "module delta { };");
  const uint16_t a = w.AddChannel(s, "delta/a", "cdr", {{"qos", "stream"}});
  const uint16_t b = w.AddChannel(s, "delta/b", "cdr");
  for (int i = 0; i < n; ++i) {
    const auto data = Payload(i);
    w.Write({i % 2 ? b : a, static_cast<uint32_t>(i), 1000u + static_cast<uint64_t>(i), 500u, data});
  }
  if (close) w.Close();
}

std::vector<uint8_t> Bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void Save(const fs::path& p, const std::vector<uint8_t>& b) {
  std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), static_cast<long>(b.size()));
}

TEST(McapFileTest, MessagesSurviveARoundTripOverSeveralChunksWithStatisticsAndAFooter) {
  const auto p = TempFile("roundtrip");
  WriteSample(p, 40);
  const McapContents c = ReadMcap(p.string());
  EXPECT_TRUE(c.complete) << c.truncation;
  EXPECT_EQ(c.library, "delta-record");
  ASSERT_EQ(c.messages.size(), 40u);
  EXPECT_GT(c.chunks, 3u);
  ASSERT_TRUE(c.statistics.has_value());
  EXPECT_EQ(c.statistics->message_count, 40u);
  EXPECT_EQ(c.statistics->chunk_count, c.chunks);
  EXPECT_EQ(c.statistics->channel_message_counts.at(0), 20u);
  EXPECT_EQ(c.statistics->message_start_ns, 1000u);
  EXPECT_EQ(c.statistics->message_end_ns, 1039u);
  ASSERT_EQ(c.channels.size(), 2u);
  EXPECT_EQ(c.channels.at(0).metadata.at("qos"), "stream");
  EXPECT_EQ(c.schemas.at(1).encoding, "omgidl");
  for (int i = 0; i < 40; ++i) {
    EXPECT_EQ(c.messages[i].data, Payload(i));
    EXPECT_EQ(c.messages[i].sequence, static_cast<uint32_t>(i));
    EXPECT_EQ(c.messages[i].channel_id, i % 2);
  }
  fs::remove(p);
}

TEST(McapFileTest, AScanHandsEachMessageOverWhereItLiesInTheMappedFile) {
  const auto p = TempFile("scan");
  WriteSample(p, 40);
  const McapContents copied = ReadMcap(p.string());
  const McapFile file(p.string());
  const auto bytes = file.bytes();
  size_t n = 0;
  const McapContents scanned = ScanMcap(file, [&](const McapMessageView& m) {
    ASSERT_LT(n, copied.messages.size());
    // A view into the mapping, not a copy: nothing of the file is held by the reader.
    EXPECT_GE(m.data.data(), bytes.data());
    EXPECT_LE(m.data.data() + m.data.size(), bytes.data() + bytes.size());
    EXPECT_TRUE(
        std::equal(m.data.begin(), m.data.end(), copied.messages[n].data.begin(), copied.messages[n].data.end()));
    EXPECT_EQ(m.log_time_ns, copied.messages[n].log_time_ns);
    ++n;
  });
  EXPECT_EQ(n, 40u);
  EXPECT_TRUE(scanned.messages.empty());
  EXPECT_TRUE(scanned.complete);
  EXPECT_EQ(scanned.chunks, copied.chunks);
  EXPECT_EQ(scanned.channels.size(), 2u);
  const std::string info = DescribeMcap(p.string());
  EXPECT_NE(info.find("messages:  40 in " + std::to_string(copied.chunks) + " chunk(s)"), std::string::npos) << info;
  EXPECT_NE(info.find("      20 msgs"), std::string::npos) << info;
  fs::remove(p);
  EXPECT_THROW(McapFile(p.string()), McapError);
}

TEST(McapFileTest, AFileCutInsideAChunkIsReadUpToTheLastCompleteChunkAndSaysSo) {
  const auto p = TempFile("full"), cut = TempFile("cut");
  WriteSample(p, 40);
  const McapContents full = ReadMcap(p.string());
  auto bytes = Bytes(p);
  // Cut in the middle of the file: somewhere inside a chunk of the data section.
  bytes.resize(bytes.size() / 2);
  Save(cut, bytes);
  const McapContents c = ReadMcap(cut.string());
  EXPECT_FALSE(c.complete);
  EXPECT_NE(c.truncation.find("cut off"), std::string::npos) << c.truncation;
  EXPECT_FALSE(c.statistics.has_value());
  EXPECT_GT(c.messages.size(), 0u);
  EXPECT_LT(c.messages.size(), full.messages.size());
  EXPECT_LT(c.chunks, full.chunks);
  for (size_t i = 0; i < c.messages.size(); ++i) EXPECT_EQ(c.messages[i].data, full.messages[i].data);
  fs::remove(p);
  fs::remove(cut);
}

TEST(McapFileTest, AWriterThatNeverClosesLeavesEveryFlushedChunkReadable) {
  const auto p = TempFile("killed"), copy = TempFile("killed_copy");
  {
    McapWriter w(p.string(), {.chunk_bytes = 1 << 20});
    const uint16_t s = w.AddSchema("delta::msg::MocapPose", "omgidl", "x");
    const uint16_t ch = w.AddChannel(s, "delta/a", "cdr");
    const auto data = Payload(1);
    for (int i = 0; i < 5; ++i) w.Write({ch, 1, 10, 10, data});
    w.FlushChunk();
    w.Write({ch, 2, 20, 20, data});  // still in the open chunk when the copy is taken
    fs::copy_file(p, copy, fs::copy_options::overwrite_existing);
  }
  const McapContents c = ReadMcap(copy.string());
  EXPECT_FALSE(c.complete);
  EXPECT_NE(c.truncation.find("before the data end"), std::string::npos) << c.truncation;
  EXPECT_EQ(c.messages.size(), 5u);
  EXPECT_EQ(c.chunks, 1u);
  EXPECT_EQ(ReadMcap(p.string()).messages.size(), 6u);  // the destructor closed the original
  fs::remove(p);
  fs::remove(copy);
}

TEST(McapFileTest, ACorruptChunkAndAForeignFileAreErrorsNamingTheProblem) {
  const auto p = TempFile("corrupt");
  WriteSample(p, 10);
  auto bytes = Bytes(p);
  const std::vector<uint8_t> needle = Payload(3);
  auto at = std::search(bytes.begin(), bytes.end(), needle.begin(), needle.end());
  ASSERT_NE(at, bytes.end());
  at[4] ^= 0xff;
  Save(p, bytes);
  try {
    ReadMcap(p.string());
    ADD_FAILURE() << "a flipped byte inside a chunk was read";
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find("CRC does not match"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("Chunk record at byte"), std::string::npos) << e.what();
  }
  Save(p, {'h', 'e', 'l', 'l', 'o', ',', ' ', 'w', 'o', 'r', 'l', 'd'});
  try {
    ReadMcap(p.string());
    ADD_FAILURE() << "a text file was read as MCAP";
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find("is not an MCAP file"), std::string::npos) << e.what();
  }
  fs::remove(p);
}

TEST(McapFileTest, AnUnwritablePathIsAnErrorNamingThePathAndTheReason) {
  try {
    McapWriter w("/nonexistent_dir_for_delta/x.mcap");
    ADD_FAILURE() << "opened a file in a directory that does not exist";
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent_dir_for_delta/x.mcap"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No such file"), std::string::npos) << e.what();
  }
}

TEST(CdrSampleTest, ValidBytesDecodeAndTruncatedOrForeignBytesAreRefusedWithTheReason) {
  // MocapPose as Cyclone writes it: header 00 01 00 00, then the fields little-endian.
  msg::MocapPose in{};
  in.header.stamp_ns = 1234567;
  in.header.seq = 9;
  in.p_WB_m[2] = 1.25;
  const auto* desc = msg::MsgTraits<msg::MocapPose>::descriptor();
  dds_ostream_t os;
  dds_ostream_init(&os, 0, 1);
  ASSERT_NE(dds_stream_write(&os, reinterpret_cast<const char*>(&in), desc->m_ops), nullptr);
  std::vector<uint8_t> cdr = {0x00, 0x01, 0x00, 0x00};
  cdr.insert(cdr.end(), os.m_buffer, os.m_buffer + os.m_index);
  dds_ostream_fini(&os);

  msg::MocapPose out{};
  std::string why;
  ASSERT_TRUE(DecodeCdr(*desc, cdr, &out, &why)) << why;
  EXPECT_EQ(out.header.stamp_ns, 1234567);
  EXPECT_EQ(out.header.seq, 9u);
  EXPECT_EQ(out.p_WB_m[2], 1.25);

  std::vector<uint8_t> short_body(cdr.begin(), cdr.begin() + 12);
  EXPECT_FALSE(DecodeCdr(*desc, short_body, &out, &why));
  EXPECT_NE(why.find("not a valid delta::msg::MocapPose"), std::string::npos) << why;
  std::vector<uint8_t> pl = cdr;
  pl[1] = 0x03;  // parameter-list CDR: not what a @final type is written as
  EXPECT_FALSE(DecodeCdr(*desc, pl, &out, &why));
  EXPECT_NE(why.find("encapsulation"), std::string::npos) << why;
}

}  // namespace
}  // namespace delta::recording
