#pragma once
// One entry of a board: N slots in shared memory, one writer, any readers.
// See format.hpp for the protocol. This is the untyped mechanism; board.hpp
// wraps it in typed handles.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "slat/core/time.hpp"
#include "slat/shm/format.hpp"

namespace slat::shm {

/// What a reader got with a value.
struct SampleInfo {
  std::uint64_t version = 0;  // 1, 2, 3 ... in the order the writer wrote them
  core::Nanoseconds stamp_ns = 0;    // the data's time, as the writer gave it
  core::Nanoseconds written_ns = 0;  // monotonic time of the commit
};

class EntrySlots {
 public:
  EntrySlots() = default;
  EntrySlots(std::byte* control, std::size_t payload_size, std::size_t slot_stride,
             std::uint32_t slot_count);

  // --- writer side (one writer only) ---

  /// Opens the slot that will hold the next version and marks it as being
  /// written. Readers holding a view of its old content see it turn invalid.
  std::byte* begin_write() noexcept;
  /// Publishes the slot opened by begin_write() and wakes waiting readers.
  void commit(core::Nanoseconds stamp_ns) noexcept;
  /// begin_write + copy + commit.
  void write(std::span<const std::byte> value, core::Nanoseconds stamp_ns) noexcept;

  // --- reader side ---

  /// Copies the latest complete value into out (payload_size bytes). nullopt
  /// when nothing was ever written. Never blocks: it retries only while the
  /// writer overtakes it, which needs two complete writes within one copy;
  /// after 1000 such retries in a row it gives up with nullopt as well (a
  /// writer that fast leaves nothing to read anyway).
  std::optional<SampleInfo> read(std::span<std::byte> out) const noexcept;
  /// The latest complete version without reading it (0: never written).
  std::uint64_t latest_version() const noexcept;
  /// Waits until a version newer than `after` is published or timeout passes.
  /// True when there is one.
  bool wait_newer(std::uint64_t after, core::Nanoseconds timeout) const noexcept;

  /// True while the next version is half written: the writer is in the
  /// middle of a write, or died there.
  bool write_in_progress() const noexcept;

  /// Zero-copy access to a slot: valid while the writer has not reused it.
  struct View {
    const std::byte* data = nullptr;
    SampleInfo info;
    const format::SlotHeader* slot = nullptr;
    /// True while the slot still holds this version. Check it after using the
    /// data: if it turned false, the data may be torn and must be dropped.
    [[nodiscard]] bool valid() const noexcept;
  };
  std::optional<View> view_latest() const noexcept;

  /// The writer's commits also beat this heartbeat (the board header's):
  /// every write is a sign of life.
  void beat_on_commit(std::atomic<std::int64_t>* heartbeat) noexcept { heartbeat_ = heartbeat; }

  std::size_t payload_size() const noexcept { return payload_size_; }
  std::uint32_t slot_count() const noexcept { return slot_count_; }

  /// Bytes an entry with these parameters takes in the segment.
  static std::size_t footprint(std::size_t payload_size, std::uint32_t slot_count) noexcept;
  static std::size_t stride(std::size_t payload_size) noexcept;

 private:
  format::SlotHeader* slot_header(std::uint64_t version) const noexcept;
  std::byte* slot_payload(std::uint64_t version) const noexcept;

  format::EntryControl* control_ = nullptr;
  std::byte* slots_ = nullptr;
  std::size_t payload_size_ = 0;
  std::size_t slot_stride_ = 0;
  std::uint32_t slot_count_ = 0;
  std::uint64_t writing_ = 0;  // version opened by begin_write (writer only)
  std::atomic<std::int64_t>* heartbeat_ = nullptr;
};

}  // namespace slat::shm
