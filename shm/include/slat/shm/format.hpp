#pragma once
// The byte layout of a board segment. Everything here lives in shared memory:
// plain data and lock-free atomics only, no pointers, no Boost segment
// manager (its internal mutex deadlocks when a process dies holding it), no
// process-shared mutex (Boost 1.74 has no robust one).
//
//   [SegmentHeader][schema JSON text][entry 0][entry 1]...
//   entry = [EntryControl][slot 0][slot 1]...,  slot = [SlotHeader][payload]
//
// Every entry keeps N >= 2 slots. A write fills the slot after the latest
// one and publishes it only when it is complete, so a writer that dies at any
// instruction leaves the latest complete value untouched in its own slot.
// Each slot carries a sequence word (odd while written, 2 * version when
// complete): readers copy and re-check it (a seqlock per slot) and never wait
// for the writer; the writer never waits for a reader.
#include <atomic>
#include <cstddef>
#include <cstdint>

namespace slat::shm::format {

inline constexpr char kMagic[8] = {'S', 'L', 'A', 'T', 'B', 'R', 'D', '\0'};
/// Bump when anything in this file changes.
inline constexpr std::uint32_t kLayoutVersion = 2;
inline constexpr std::size_t kMaxEntries = 32;
inline constexpr std::size_t kMaxNameLength = 47;
inline constexpr std::size_t kAlignment = 64;  // a cache line: no false sharing between slots

static_assert(std::atomic<std::uint64_t>::is_always_lock_free);
static_assert(std::atomic<std::int64_t>::is_always_lock_free);
static_assert(std::atomic<std::uint32_t>::is_always_lock_free);

enum class EntryKind : std::uint32_t { latest = 1, ring = 2 };

struct EntryRecord {
  char name[kMaxNameLength + 1];
  std::uint64_t offset;        // of its EntryControl from the segment start
  std::uint64_t payload_size;  // sizeof the representation
  std::uint64_t slot_stride;   // bytes from one slot to the next
  std::uint32_t slot_count;
  EntryKind kind;
  // Hash of the entry's type description, so that a reader that knows only
  // this entry's type (not the whole board) can check it before reading.
  std::uint64_t type_hash;
};

struct alignas(kAlignment) SegmentHeader {
  char magic[8];
  std::uint32_t layout_version;
  std::uint32_t boost_version;
  std::uint64_t schema_hash;
  std::uint64_t total_size;
  std::uint64_t schema_offset;
  std::uint64_t schema_size;
  std::uint32_t entry_count;
  std::uint32_t reserved;
  // Writer identity: pid plus the kernel's start time of that pid (clock
  // ticks since boot, /proc/PID/stat field 22), so a recycled pid is not
  // taken for the old writer. pid 0: no writer (it stopped cleanly).
  std::atomic<std::int32_t> writer_pid;
  std::atomic<std::uint64_t> writer_start_ticks;
  std::atomic<std::int64_t> writer_claimed_ns;  // monotonic time the writer took the board
  std::atomic<std::int64_t> heartbeat_ns;       // monotonic time of the writer's last sign of life
  std::atomic<std::uint64_t> writer_generation;  // how many writers have taken this board
  EntryRecord entries[kMaxEntries];
};

struct alignas(kAlignment) EntryControl {
  std::atomic<std::uint64_t> latest;  // version of the latest complete write; 0: never written
  // Futex word for wait-for-next: the low 32 bits of latest, stored after it.
  std::atomic<std::uint32_t> notify;
  // Readers blocked in a wait; the writer only calls futex wake when it is not 0.
  std::atomic<std::uint32_t> waiters;
};

struct alignas(kAlignment) SlotHeader {
  std::atomic<std::uint64_t> sequence;  // 2v - 1 while version v is written, 2v when complete
  std::atomic<std::int64_t> stamp_ns;   // the data's own time (sim or monotonic), set by the writer
  std::atomic<std::int64_t> written_ns;  // monotonic time of the commit
};

constexpr std::uint64_t align_up(std::uint64_t n) {
  return (n + kAlignment - 1) / kAlignment * kAlignment;
}

}  // namespace slat::shm::format
