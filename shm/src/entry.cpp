#include "slat/shm/entry.hpp"

#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstring>
#include <ctime>

namespace slat::shm {

namespace {

using format::EntryControl;
using format::SlotHeader;

// The futex word lives in a shared mapping, so the shared (not _PRIVATE)
// operations are the ones that reach other processes.
void futex_wait(const std::atomic<std::uint32_t>* word, std::uint32_t expected,
                core::Nanoseconds timeout) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(timeout / core::kNanosPerSecond);
  ts.tv_nsec = static_cast<long>(timeout % core::kNanosPerSecond);
  syscall(SYS_futex, reinterpret_cast<const std::uint32_t*>(word), FUTEX_WAIT, expected, &ts,
          nullptr, 0);
}

void futex_wake_all(std::atomic<std::uint32_t>* word) noexcept {
  syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(word), FUTEX_WAKE, INT_MAX, nullptr,
          nullptr, 0);
}

constexpr std::uint64_t complete(std::uint64_t version) { return 2 * version; }
constexpr std::uint64_t writing(std::uint64_t version) { return 2 * version - 1; }

// A reader that the writer overtakes this often in a row gives up for now;
// with >= 2 slots that needs the writer to finish two writes per copy.
constexpr int kMaxReadAttempts = 1000;

}  // namespace

EntrySlots::EntrySlots(std::byte* control, std::size_t payload_size, std::size_t slot_stride,
                       std::uint32_t slot_count)
    : control_(reinterpret_cast<EntryControl*>(control)),
      slots_(control + format::align_up(sizeof(EntryControl))),
      payload_size_(payload_size),
      slot_stride_(slot_stride),
      slot_count_(slot_count) {}

std::size_t EntrySlots::stride(std::size_t payload_size) noexcept {
  return format::align_up(sizeof(SlotHeader)) + format::align_up(payload_size);
}

std::size_t EntrySlots::footprint(std::size_t payload_size, std::uint32_t slot_count) noexcept {
  return format::align_up(sizeof(EntryControl)) + stride(payload_size) * slot_count;
}

SlotHeader* EntrySlots::slot_header(std::uint64_t version) const noexcept {
  return reinterpret_cast<SlotHeader*>(slots_ + (version % slot_count_) * slot_stride_);
}

std::byte* EntrySlots::slot_payload(std::uint64_t version) const noexcept {
  return reinterpret_cast<std::byte*>(slot_header(version)) +
         format::align_up(sizeof(SlotHeader));
}

std::byte* EntrySlots::begin_write() noexcept {
  writing_ = control_->latest.load(std::memory_order_relaxed) + 1;
  auto* slot = slot_header(writing_);
  slot->sequence.store(writing(writing_), std::memory_order_relaxed);
  // Readers that see the payload change must also see the odd sequence.
  std::atomic_thread_fence(std::memory_order_release);
  return slot_payload(writing_);
}

void EntrySlots::commit(core::Nanoseconds stamp_ns) noexcept {
  auto* slot = slot_header(writing_);
  const core::Nanoseconds now = core::monotonic_ns();
  slot->stamp_ns.store(stamp_ns, std::memory_order_relaxed);
  slot->written_ns.store(now, std::memory_order_relaxed);
  if (heartbeat_) heartbeat_->store(now, std::memory_order_relaxed);
  slot->sequence.store(complete(writing_), std::memory_order_release);
  // seq_cst on latest/notify and waiters pairs with wait_newer(): either the
  // waiter sees the new version or the writer sees the waiter and wakes it.
  control_->latest.store(writing_, std::memory_order_seq_cst);
  control_->notify.store(static_cast<std::uint32_t>(writing_), std::memory_order_seq_cst);
  if (control_->waiters.load(std::memory_order_seq_cst) != 0) futex_wake_all(&control_->notify);
}

void EntrySlots::write(std::span<const std::byte> value, core::Nanoseconds stamp_ns) noexcept {
  std::byte* dst = begin_write();
  std::memcpy(dst, value.data(), std::min(value.size(), payload_size_));
  commit(stamp_ns);
}

std::uint64_t EntrySlots::latest_version() const noexcept {
  return control_->latest.load(std::memory_order_acquire);
}

std::optional<SampleInfo> EntrySlots::read(std::span<std::byte> out) const noexcept {
  for (int attempt = 0; attempt < kMaxReadAttempts; ++attempt) {
    const std::uint64_t version = control_->latest.load(std::memory_order_acquire);
    if (version == 0) return std::nullopt;
    const auto* slot = slot_header(version);
    const std::uint64_t before = slot->sequence.load(std::memory_order_acquire);
    if (before != complete(version)) continue;  // overtaken: the slot holds a newer write
    SampleInfo info{version, slot->stamp_ns.load(std::memory_order_relaxed),
                    slot->written_ns.load(std::memory_order_relaxed)};
    // A racing write may tear this copy; the sequence check below finds it.
    std::memcpy(out.data(), slot_payload(version), std::min(out.size(), payload_size_));
    std::atomic_thread_fence(std::memory_order_acquire);
    if (slot->sequence.load(std::memory_order_relaxed) == before) return info;
  }
  return std::nullopt;
}

bool EntrySlots::write_in_progress() const noexcept {
  const std::uint64_t next = latest_version() + 1;
  return slot_header(next)->sequence.load(std::memory_order_acquire) == writing(next);
}

bool EntrySlots::View::valid() const noexcept {
  std::atomic_thread_fence(std::memory_order_acquire);
  return slot->sequence.load(std::memory_order_relaxed) == complete(info.version);
}

std::optional<EntrySlots::View> EntrySlots::view_latest() const noexcept {
  for (int attempt = 0; attempt < kMaxReadAttempts; ++attempt) {
    const std::uint64_t version = control_->latest.load(std::memory_order_acquire);
    if (version == 0) return std::nullopt;
    const auto* slot = slot_header(version);
    if (slot->sequence.load(std::memory_order_acquire) != complete(version)) continue;
    View view{slot_payload(version),
              {version, slot->stamp_ns.load(std::memory_order_relaxed),
               slot->written_ns.load(std::memory_order_relaxed)},
              slot};
    if (view.valid()) return view;
  }
  return std::nullopt;
}

bool EntrySlots::wait_newer(std::uint64_t after, core::Nanoseconds timeout) const noexcept {
  if (latest_version() > after) return true;
  const core::Nanoseconds deadline = core::monotonic_ns() + timeout;
  control_->waiters.fetch_add(1, std::memory_order_seq_cst);
  bool newer = false;
  while (true) {
    const std::uint32_t seen = control_->notify.load(std::memory_order_seq_cst);
    if (control_->latest.load(std::memory_order_seq_cst) > after) {
      newer = true;
      break;
    }
    const core::Nanoseconds remaining = deadline - core::monotonic_ns();
    if (remaining <= 0) break;
    futex_wait(&control_->notify, seen, remaining);
  }
  control_->waiters.fetch_sub(1, std::memory_order_seq_cst);
  return newer;
}

}  // namespace slat::shm
