#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "wheelchair_hw/lcm_log_reader.h"
#include "wheelchair_hw/lcm_log_writer.h"
#include "wheelchair_hw/test_scratch_dir.h"

using namespace wheelchair_hw;

namespace {

std::vector<uint8_t> readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), {});
}

void writeFile(const std::string& path, const std::vector<uint8_t>& bytes, size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(size));
}

// Reads every event; the error offset, or -1 at a clean end.
int64_t readAll(const std::string& path, std::vector<LcmLogEvent>* events = nullptr, std::string* what = nullptr) {
  try {
    LcmLogReader r(path);
    LcmLogEvent ev;
    while (r.next(ev)) {
      if (events) events->push_back(ev);
    }
    return -1;
  } catch (const LcmLogError& e) {
    if (what) *what = e.what();
    return static_cast<int64_t>(e.offset());
  }
}

// Three events; their offsets in `offsets`.
std::string sampleLog(std::vector<uint64_t>& offsets) {
  const std::string path = wheelchair_hw::testing::scratchDir() + "/drive.lcmlog";
  LcmLogWriter w(path);
  const std::vector<uint8_t> a = {1, 2, 3}, b(300, 0xEE), c;
  w.write("HW_SERIAL_front", 1000, a.data(), a.size());
  w.write("HW_CAN_can0", 2000, b.data(), b.size());
  w.write("HW_MOTOR_CMD", 3000, c.data(), c.size());
  EXPECT_EQ(w.events(), 3);
  w.close();
  offsets = {0, 28 + 15 + 3, 28 + 15 + 3 + 28 + 11 + 300};
  return path;
}

}  // namespace

TEST(LcmLog, WritesAndReadsBackInOrder) {
  std::vector<uint64_t> offsets;
  const std::string path = sampleLog(offsets);
  std::vector<LcmLogEvent> ev;
  ASSERT_EQ(readAll(path, &ev), -1);
  ASSERT_EQ(ev.size(), 3u);
  EXPECT_EQ(ev[0].channel, "HW_SERIAL_front");
  EXPECT_EQ(ev[0].data, (std::vector<uint8_t>{1, 2, 3}));
  EXPECT_EQ(ev[0].timestamp_us, 1000);
  EXPECT_EQ(ev[1].channel, "HW_CAN_can0");
  EXPECT_EQ(ev[1].data.size(), 300u);
  EXPECT_EQ(ev[2].channel, "HW_MOTOR_CMD");
  EXPECT_TRUE(ev[2].data.empty());
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(ev[i].eventnum, static_cast<int64_t>(i));
    EXPECT_EQ(ev[i].offset, offsets[i]);
  }
}

TEST(LcmLog, EveryTruncationIsReportedAtTheEventItCuts) {
  std::vector<uint64_t> offsets;
  const std::string path = sampleLog(offsets);
  const std::vector<uint8_t> bytes = readFile(path);
  const std::string cut = wheelchair_hw::testing::scratchDir() + "/cut.lcmlog";
  for (size_t n = 1; n < bytes.size(); ++n) {
    writeFile(cut, bytes, n);
    uint64_t expected = 0;
    for (uint64_t o : offsets) {
      if (o < n) expected = o;
    }
    const bool clean = n == offsets[1] || n == offsets[2];
    std::string what;
    const int64_t at = readAll(cut, nullptr, &what);
    if (clean) {
      EXPECT_EQ(at, -1) << n;
    } else {
      EXPECT_EQ(at, static_cast<int64_t>(expected)) << "cut at " << n << ": " << what;
      EXPECT_NE(what.find(cut), std::string::npos) << what;
    }
  }
}

TEST(LcmLog, GarbageAndForeignFilesAreReportedWithTheirOffset) {
  std::vector<uint64_t> offsets;
  const std::string path = sampleLog(offsets);
  std::vector<uint8_t> bytes = readFile(path);
  // Garbage over the second event's magic: reported where the first ends.
  bytes[offsets[1]] = 0x00;
  const std::string bad = wheelchair_hw::testing::scratchDir() + "/bad.lcmlog";
  writeFile(bad, bytes, bytes.size());
  std::vector<LcmLogEvent> ev;
  std::string what;
  EXPECT_EQ(readAll(bad, &ev, &what), static_cast<int64_t>(offsets[1]));
  EXPECT_TRUE(ev.empty());  // the first event is rejected with what follows it
  EXPECT_NE(what.find("byte " + std::to_string(offsets[1])), std::string::npos) << what;

  // An impossible channel length.
  bytes = readFile(path);
  bytes[offsets[2] + 20] = 0x7F;
  writeFile(bad, bytes, bytes.size());
  EXPECT_EQ(readAll(bad, nullptr, &what), static_cast<int64_t>(offsets[2] + 20)) << what;

  // Not a log at all.
  const std::string text = wheelchair_hw::testing::scratchDir() + "/notes.txt";
  const std::string hello = "hello, this is not an LCM log\n";
  writeFile(text, std::vector<uint8_t>(hello.begin(), hello.end()), hello.size());
  EXPECT_EQ(readAll(text, nullptr, &what), 0);
  EXPECT_NE(what.find("not an LCM log"), std::string::npos) << what;

  // Missing and empty files.
  EXPECT_EQ(readAll("/nonexistent/drive.lcmlog", nullptr, &what), 0);
  EXPECT_NE(what.find("/nonexistent/drive.lcmlog"), std::string::npos) << what;
  const std::string empty = wheelchair_hw::testing::scratchDir() + "/empty.lcmlog";
  writeFile(empty, {}, 0);
  EXPECT_EQ(readAll(empty), -1);
}

TEST(LcmLog, WriterRejectsBadInputClearly) {
  EXPECT_THROW(LcmLogWriter("/nonexistent/dir/x.lcmlog"), std::runtime_error);
  LcmLogWriter w(wheelchair_hw::testing::scratchDir() + "/x.lcmlog");
  EXPECT_THROW(w.write("", 0, nullptr, 0), std::runtime_error);
  EXPECT_THROW(w.write(std::string(1000, 'x'), 0, nullptr, 0), std::runtime_error);
  w.close();
  EXPECT_THROW(w.write("A", 0, nullptr, 0), std::runtime_error);
}
