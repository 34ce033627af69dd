// The typed board declaration (board_spec.hpp): one declaration gives the
// layout, the writer and the readers; readers open lazily; a part of a board
// is read from the segment's own schema.
#include <gtest/gtest.h>

#include "slat/shm/board_spec.hpp"
#include "slat/testing/unique_ns.hpp"
#include "test_types.hpp"

namespace {

using namespace slat;

using TestBoard = shm::BoardSpec<"spec", shm::Latest<"point", test::Point>, shm::Latest<"sample", test::Sample>,
                                 shm::Ring<"frames", test::Checked<4096>, 3>>;
using PointOnly = shm::BoardPart<"spec", shm::Latest<"point", test::Point>>;

TEST(BoardSpec, LayoutIsTheOneDeclared) {
  shm::BoardLayout by_hand("spec");
  by_hand.latest<test::Point>("point").latest<test::Sample>("sample").ring<test::Checked<4096>>("frames", 3);
  EXPECT_EQ(TestBoard::layout().schema_text(), by_hand.schema_text());
  EXPECT_EQ(TestBoard::kind, "spec");
  EXPECT_EQ(TestBoard::index_of<"frames">(), 2u);
}

TEST(BoardSpec, WriterAndReaderMeetByEntryName) {
  test::ScopedNamespace ns;
  shm::Reader<TestBoard> reader(ns.board("spec", 1, 1));
  EXPECT_FALSE(reader.read<"point">()) << "no board yet: nothing to read, no error";
  shm::Writer<TestBoard> writer(ns.board("spec", 1, 1));
  EXPECT_FALSE(reader.read<"point">()) << "the board exists, the entry was never written";
  writer.write<"point">({1.5f, -2.0f}, 42);
  const auto point = reader.read<"point">();
  ASSERT_TRUE(point);
  EXPECT_EQ(point->value.x, 1.5f);
  EXPECT_EQ(point->info.stamp_ns, 42);
  EXPECT_EQ(writer.version<"point">(), 1u);

  auto& slot = writer.entry<"frames">().begin();
  slot.fill(7);
  writer.entry<"frames">().commit(43);
  const auto frame = reader.entry<"frames">().latest();
  ASSERT_TRUE(frame);
  EXPECT_TRUE((*frame)->consistent());
  EXPECT_EQ((*frame)->sequence, 7u);
}

TEST(BoardSpec, PartOfABoardReadsItsEntriesFromTheStoredSchema) {
  test::ScopedNamespace ns;
  shm::Writer<TestBoard> writer(ns.board("spec", 1, 1));
  writer.write<"point">({3.0f, 4.0f}, 5);
  shm::Reader<PointOnly> part(ns.board("spec", 1, 1));
  const auto point = part.read<"point">();
  ASSERT_TRUE(point);
  EXPECT_EQ(point->value.y, 4.0f);
}

TEST(BoardSpec, AWholeBoardOfAnotherLayoutIsRefused) {
  test::ScopedNamespace ns;
  using Other = shm::BoardSpec<"spec", shm::Latest<"point", test::Point>>;
  shm::Writer<Other> writer(ns.board("spec", 1, 1));
  shm::Reader<TestBoard> reader(ns.board("spec", 1, 1));
  EXPECT_THROW(reader.read<"point">(), shm::LayoutMismatch);
}

TEST(BoardSpec, EnumsAreNamedInTheSchemaAndWhenDecoded) {
  test::ScopedNamespace ns;
  using EnumBoard = shm::BoardSpec<"enums", shm::Latest<"mode", test::WithMode>>;
  shm::Writer<EnumBoard> writer(ns.board("enums", 1, 1));
  writer.write<"mode">({test::Mode::walk, static_cast<test::Mode>(9)}, 1);
  const auto board = shm::BoardReader::open_any(ns.board("enums", 1, 1));
  const auto value = board.read_json("mode");
  ASSERT_TRUE(value);
  EXPECT_EQ(value->first["mode"], "walk");
  EXPECT_EQ(value->first["unnamed"], 9) << "a value without a name stays a number";
  EXPECT_NE(board.schema().dump().find(R"("enum":["stand","walk"])"), std::string::npos);
}

}  // namespace
