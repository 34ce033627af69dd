// Blackboard behaviour inside one process; tests/process has the
// cross-process and crash tests.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <thread>

#include "slat/shm/board.hpp"
#include "slat/testing/unique_ns.hpp"
#include "test_types.hpp"

using namespace slat;
using slat::test::Checked;
using slat::test::Point;
using slat::test::Sample;

namespace {
shm::BoardLayout sample_layout() {
  shm::BoardLayout layout("probe");
  layout.latest<Sample>("sample").latest<Point>("point").ring<Checked<4096>>("image", 4);
  return layout;
}
}  // namespace

TEST(Board, NamesFollowTheConvention) {
  shm::BoardName n{"slat", 1, 3, "motion"};
  EXPECT_EQ(n.segment(), "slat.1.3.motion");
  EXPECT_EQ(shm::BoardName::parse("slat.1.3.motion"), n);
  EXPECT_FALSE(shm::BoardName::parse("slat.1.3.motion.new.42"));
  EXPECT_FALSE(shm::BoardName::parse("slat.x.3.motion"));
  EXPECT_THROW((shm::BoardName{"bad ns", 1, 1, "motion"}.segment()), std::invalid_argument);
  EXPECT_THROW((shm::BoardName{"ns", 300, 1, "motion"}.segment()), std::invalid_argument);
}

TEST(Board, WriterAndReaderExchangeValues) {
  test::ScopedNamespace ns;
  shm::BoardWriter writer(ns.board("probe"), sample_layout());
  auto out = writer.latest<Sample>("sample");
  auto reader = shm::BoardReader::open(ns.board("probe"), sample_layout());
  auto in = reader.latest<Sample>("sample");
  EXPECT_FALSE(in.read());
  for (int i = 1; i <= 10; ++i) {
    Sample s;
    s.stamp = i;
    s.value = i * 0.5;
    out.write(s, 1000 + i);
    const auto got = in.read();
    ASSERT_TRUE(got);
    EXPECT_EQ(got->value.stamp, i);
    EXPECT_EQ(got->info.version, static_cast<std::uint64_t>(i));
    EXPECT_EQ(got->info.stamp_ns, 1000 + i);
  }
}

TEST(Board, SegmentIsOwnerOnly) {
  test::ScopedNamespace ns;
  shm::BoardWriter writer(ns.board("probe"), sample_layout());
  struct stat st {};
  ASSERT_EQ(stat(("/dev/shm/" + ns.board("probe").segment()).c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
}

TEST(Board, ReaderRefusesAnotherLayoutNamingBothHashes) {
  test::ScopedNamespace ns;
  shm::BoardWriter writer(ns.board("probe"), sample_layout());
  shm::BoardLayout other("probe");
  other.latest<Point>("sample");
  try {
    shm::BoardReader::open(ns.board("probe"), other);
    FAIL() << "expected a layout mismatch";
  } catch (const shm::LayoutMismatch& e) {
    const std::string what = e.what();
    char expected_hash[19];
    std::snprintf(expected_hash, sizeof expected_hash, "0x%016llx",
                  static_cast<unsigned long long>(other.schema_hash()));
    char found_hash[19];
    std::snprintf(found_hash, sizeof found_hash, "0x%016llx",
                  static_cast<unsigned long long>(sample_layout().schema_hash()));
    EXPECT_NE(what.find(expected_hash), std::string::npos) << what;
    EXPECT_NE(what.find(found_hash), std::string::npos) << what;
    EXPECT_NE(what.find(ns.board("probe").segment()), std::string::npos) << what;
  }
}

TEST(Board, WriterRefusesAnotherLayoutToo) {
  test::ScopedNamespace ns;
  { shm::BoardWriter writer(ns.board("probe"), sample_layout()); }
  shm::BoardLayout other("probe");
  other.latest<Point>("point");
  EXPECT_THROW(shm::BoardWriter(ns.board("probe"), other), shm::LayoutMismatch);
}

TEST(Board, SecondLiveWriterIsRefused) {
  test::ScopedNamespace ns;
  shm::BoardWriter writer(ns.board("probe"), sample_layout());
  EXPECT_THROW(shm::BoardWriter(ns.board("probe"), sample_layout()), shm::WriterConflict);
}

TEST(Board, NewWriterTakesOverAndKeepsValues) {
  test::ScopedNamespace ns;
  {
    shm::BoardWriter first(ns.board("probe"), sample_layout());
    Sample s;
    s.stamp = 42;
    first.latest<Sample>("sample").write(s);
    EXPECT_FALSE(first.took_over());
  }
  auto reader = shm::BoardReader::open(ns.board("probe"), sample_layout());
  EXPECT_FALSE(reader.writer_status().alive);
  EXPECT_EQ(reader.latest<Sample>("sample").read()->value.stamp, 42);
  shm::BoardWriter second(ns.board("probe"), sample_layout());
  EXPECT_TRUE(second.took_over());
  EXPECT_TRUE(reader.writer_status().alive);
  EXPECT_EQ(reader.writer_status().generation, 2u);
  Sample s;
  s.stamp = 43;
  second.latest<Sample>("sample").write(s);
  const auto got = reader.latest<Sample>("sample").read();
  EXPECT_EQ(got->value.stamp, 43);
  EXPECT_EQ(got->info.version, 2u);
}

TEST(Board, TypedAccessChecksTheEntry) {
  test::ScopedNamespace ns;
  shm::BoardWriter writer(ns.board("probe"), sample_layout());
  EXPECT_THROW(writer.latest<Point>("sample"), shm::LayoutMismatch);
  EXPECT_THROW(writer.latest<Sample>("nothing"), shm::BoardError);
  EXPECT_THROW(writer.latest<Checked<4096>>("image"), shm::LayoutMismatch);  // a ring, not latest
}

TEST(Board, MissingBoardIsReportedAndWaitTimesOut) {
  test::ScopedNamespace ns;
  EXPECT_THROW(shm::BoardReader::open(ns.board("probe"), sample_layout()), shm::BoardNotFound);
  const auto start = core::monotonic_ns();
  EXPECT_FALSE(shm::BoardReader::wait_open(ns.board("probe"), sample_layout(),
                                           50 * core::kNanosPerMilli));
  EXPECT_GE(core::monotonic_ns() - start, 50 * core::kNanosPerMilli);
}

TEST(Board, ReaderStartedBeforeWriterSeesTheBoardAppear) {
  test::ScopedNamespace ns;
  std::thread late_writer([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    shm::BoardWriter writer(ns.board("probe"), sample_layout());
    Sample s;
    s.stamp = 7;
    writer.latest<Sample>("sample").write(s);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  });
  auto reader = shm::BoardReader::wait_open(ns.board("probe"), sample_layout(),
                                            5 * core::kNanosPerSecond);
  ASSERT_TRUE(reader);
  auto entry = reader->latest<Sample>("sample");
  EXPECT_TRUE(entry.wait_newer(0, 5 * core::kNanosPerSecond));
  EXPECT_EQ(entry.read()->value.stamp, 7);
  late_writer.join();
}

TEST(Board, WaitNewerWakesOnWriteAndTimesOutWithout) {
  test::ScopedNamespace ns;
  shm::BoardWriter writer(ns.board("probe"), sample_layout());
  auto out = writer.latest<Point>("point");
  auto in = shm::BoardReader::open(ns.board("probe"), sample_layout()).latest<Point>("point");
  const auto start = core::monotonic_ns();
  EXPECT_FALSE(in.wait_newer(0, 20 * core::kNanosPerMilli));
  EXPECT_GE(core::monotonic_ns() - start, 20 * core::kNanosPerMilli);
  std::thread t([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    out.write(Point{1, 2});
  });
  EXPECT_TRUE(in.wait_newer(0, 10 * core::kNanosPerSecond));
  EXPECT_EQ(in.version(), 1u);
  t.join();
}

TEST(Board, RingViewTurnsInvalidWhenItsSlotIsReused) {
  test::ScopedNamespace ns;
  shm::BoardWriter writer(ns.board("probe"), sample_layout());
  auto ring = writer.ring<Checked<4096>>("image");
  auto reader = shm::BoardReader::open(ns.board("probe"), sample_layout());
  auto in = reader.ring<Checked<4096>>("image");
  ring.begin().fill(1);
  ring.commit(1);
  auto view = in.latest();
  ASSERT_TRUE(view);
  EXPECT_TRUE((*view)->consistent());
  EXPECT_EQ((*view)->sequence, 1u);
  for (std::uint64_t v = 2; v <= 4; ++v) {  // 3 more writes fill the other slots
    ring.begin().fill(v);
    ring.commit(static_cast<core::Nanoseconds>(v));
    EXPECT_TRUE(view->valid());
  }
  ring.begin().fill(5);  // reuses the slot of version 1
  EXPECT_FALSE(view->valid());
  ring.commit(5);
  EXPECT_FALSE(view->valid());
  EXPECT_EQ((*in.latest())->sequence, 5u);
}

TEST(Board, GenericReaderDecodesFromTheStoredSchema) {
  test::ScopedNamespace ns;
  shm::BoardWriter writer(ns.board("probe"), sample_layout());
  Sample s;
  s.value = 3.25;
  s.points[0].x = 9;
  writer.latest<Sample>("sample").write(s, 77);
  const auto reader = shm::BoardReader::open_any(ns.board("probe"));
  const auto entries = reader.entries();
  ASSERT_EQ(entries.size(), 3u);
  EXPECT_EQ(entries[0].name, "sample");
  EXPECT_EQ(entries[0].type.name, "Sample");
  EXPECT_EQ(entries[0].version, 1u);
  EXPECT_EQ(entries[1].version, 0u);
  EXPECT_EQ(entries[2].kind, shm::format::EntryKind::ring);
  EXPECT_EQ(entries[2].slots, 4u);
  const auto value = reader.read_json("sample");
  ASSERT_TRUE(value);
  EXPECT_DOUBLE_EQ(value->first["value"].get<double>(), 3.25);
  EXPECT_DOUBLE_EQ(value->first["points"][0]["x"].get<double>(), 9.0);
  EXPECT_EQ(value->second.stamp_ns, 77);
  EXPECT_FALSE(reader.read_json("point"));
  EXPECT_THROW(reader.read_json("nothing"), shm::BoardError);
}

TEST(Board, ForeignSegmentIsRefusedNotReinterpreted) {
  test::ScopedNamespace ns;
  const auto name = ns.board("probe");
  {
    FILE* f = std::fopen(("/dev/shm/" + name.segment()).c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::string junk(8192, 'x');
    std::fwrite(junk.data(), 1, junk.size(), f);
    std::fclose(f);
  }
  EXPECT_THROW(shm::BoardReader::open_any(name), shm::LayoutMismatch);
  EXPECT_THROW(shm::BoardWriter(name, sample_layout()), shm::LayoutMismatch);
}

TEST(Board, ReplacedSegmentIsNoticed) {
  test::ScopedNamespace ns;
  auto writer = std::make_unique<shm::BoardWriter>(ns.board("probe"), sample_layout());
  const auto reader = shm::BoardReader::open(ns.board("probe"), sample_layout());
  EXPECT_FALSE(reader.replaced());
  writer.reset();
  shm::remove_board(ns.board("probe"));
  EXPECT_TRUE(reader.replaced());
  shm::BoardWriter again(ns.board("probe"), sample_layout());
  EXPECT_TRUE(reader.replaced());
}

TEST(Board, ListFindsTheNamespacesBoards) {
  test::ScopedNamespace ns;
  shm::BoardWriter a(ns.board("probe", 1, 2), sample_layout());
  shm::BoardWriter b(ns.board("probe", 1, 1), sample_layout());
  const auto boards = shm::list_boards(ns.name());
  ASSERT_EQ(boards.size(), 2u);
  EXPECT_EQ(boards[0].player, 1);
  EXPECT_EQ(boards[1].player, 2);
}

namespace {
struct OtherPoint {
  float a{};
  float b{};
  SLAT_REPRESENTATION_NAMED(OtherPoint, "Point", 1, a, b)  // Point's name, another layout
};
}  // namespace

TEST(Board, ReaderKnowingOneEntryChecksItsTypeHash) {
  test::ScopedNamespace ns;
  shm::BoardWriter writer(ns.board("probe"), sample_layout());
  writer.latest<Point>("point").write(Point{3, 4});
  const auto reader = shm::BoardReader::open_any(ns.board("probe"));
  EXPECT_FLOAT_EQ(reader.latest<Point>("point").read()->value.y, 4.0f);
  // Same size and name, other fields: refused by the type hash.
  EXPECT_THROW(reader.latest<OtherPoint>("point"), shm::LayoutMismatch);
}
