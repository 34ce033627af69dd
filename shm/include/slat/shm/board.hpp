#pragma once
// Blackboards: one shared-memory segment per board, exactly one writer.
//
// The writer declares the board's entries once (BoardLayout); the layout is
// computed when the writer creates the segment and never changes after. A
// reader opens a board against the layout it was compiled with and is refused
// with both schema hashes if the segment holds another; generic tools (the
// inspector) open any board from the schema stored in its segment.
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "slat/core/time.hpp"
#include "slat/shm/entry.hpp"
#include "slat/shm/naming.hpp"
#include "slat/shm/schema.hpp"

namespace slat::shm {

/// Any failure to create, open or use a board. The message names the board.
class BoardError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
/// The board does not exist (yet).
class BoardNotFound : public BoardError {
 public:
  using BoardError::BoardError;
};
/// The segment holds another layout, schema or format version.
class LayoutMismatch : public BoardError {
 public:
  using BoardError::BoardError;
};
/// Another live process already writes this board.
class WriterConflict : public BoardError {
 public:
  using BoardError::BoardError;
};

struct EntrySpec {
  std::string name;
  TypeInfo type;
  format::EntryKind kind = format::EntryKind::latest;
  std::uint32_t slots = 0;
};

/// The entries of one kind of board, e.g. every robot's "motion" board.
class BoardLayout {
 public:
  explicit BoardLayout(std::string kind);

  /// A small entry that readers copy: the latest complete value.
  template <Representation T>
  BoardLayout& latest(std::string name) {
    return add(std::move(name), describe<T>(), format::EntryKind::latest, kLatestSlots);
  }
  /// A large entry (camera images): a ring of `slots` slots that readers use
  /// in place; a slot stays valid for slots - 1 further writes.
  template <Representation T>
  BoardLayout& ring(std::string name, std::uint32_t slots) {
    return add(std::move(name), describe<T>(), format::EntryKind::ring, slots);
  }

  const std::string& kind() const { return kind_; }
  const std::vector<EntrySpec>& entries() const { return entries_; }
  /// The schema as stored in the segment, and its hash.
  const std::string& schema_text() const;
  std::uint64_t schema_hash() const;

  static constexpr std::uint32_t kLatestSlots = 3;

 private:
  BoardLayout& add(std::string name, TypeInfo type, format::EntryKind kind, std::uint32_t slots);
  std::string kind_;
  std::vector<EntrySpec> entries_;
  mutable std::string schema_text_;
};

class Mapping;  // a mapped segment (internal)

/// The writer's state of a board as a reader sees it.
struct WriterStatus {
  std::int32_t pid = 0;
  bool alive = false;             // the process exists and is the one that took the board
  bool stale = true;              // not alive, or its heartbeat is older than the limit
  double heartbeat_age_s = 0.0;
  std::uint64_t generation = 0;   // how many writers have taken the board so far
};

template <Representation T>
struct Sample {
  T value{};
  SampleInfo info;
};

template <Representation T>
class EntryWriter {
 public:
  EntryWriter() = default;
  EntryWriter(EntrySlots slots, std::shared_ptr<Mapping> keep) : slots_(slots), keep_(std::move(keep)) {}
  void write(const T& value, core::Nanoseconds stamp_ns) noexcept {
    slots_.write(std::span(reinterpret_cast<const std::byte*>(&value), sizeof(T)), stamp_ns);
  }
  void write(const T& value) noexcept { write(value, core::monotonic_ns()); }
  std::uint64_t version() const noexcept { return slots_.latest_version(); }

 private:
  EntrySlots slots_;
  std::shared_ptr<Mapping> keep_;
};

/// Writes large values in place: begin() gives the next slot, commit() publishes it.
template <Representation T>
class RingWriter {
 public:
  RingWriter() = default;
  RingWriter(EntrySlots slots, std::shared_ptr<Mapping> keep) : slots_(slots), keep_(std::move(keep)) {}
  /// The slot for the next value; its old content is whatever was there.
  T& begin() noexcept { return *reinterpret_cast<T*>(slots_.begin_write()); }
  void commit(core::Nanoseconds stamp_ns) noexcept { slots_.commit(stamp_ns); }
  std::uint64_t version() const noexcept { return slots_.latest_version(); }

 private:
  EntrySlots slots_;
  std::shared_ptr<Mapping> keep_;
};

template <Representation T>
class EntryReader {
 public:
  EntryReader() = default;
  EntryReader(EntrySlots slots, std::shared_ptr<Mapping> keep) : slots_(slots), keep_(std::move(keep)) {}
  /// The latest complete value; nullopt if none was written yet.
  std::optional<Sample<T>> read() const noexcept {
    std::optional<Sample<T>> sample(std::in_place);
    const auto info = read(sample->value);
    if (!info) return std::nullopt;
    sample->info = *info;
    return sample;
  }
  /// The same into a value the caller keeps (no second copy).
  std::optional<SampleInfo> read(T& out) const noexcept {
    return slots_.read(std::span(reinterpret_cast<std::byte*>(&out), sizeof(T)));
  }
  std::uint64_t version() const noexcept { return slots_.latest_version(); }
  /// Blocks until a version newer than `after` exists, at most `timeout`.
  bool wait_newer(std::uint64_t after, core::Nanoseconds timeout) const noexcept {
    return slots_.wait_newer(after, timeout);
  }

 private:
  EntrySlots slots_;
  std::shared_ptr<Mapping> keep_;
};

/// Reads large values in place, without copying them.
template <Representation T>
class RingReader {
 public:
  struct View {
    EntrySlots::View raw;
    const T& operator*() const noexcept { return *reinterpret_cast<const T*>(raw.data); }
    const T* operator->() const noexcept { return reinterpret_cast<const T*>(raw.data); }
    const SampleInfo& info() const noexcept { return raw.info; }
    /// False once the writer reused the slot: drop whatever was computed from it.
    bool valid() const noexcept { return raw.valid(); }
  };
  RingReader() = default;
  RingReader(EntrySlots slots, std::shared_ptr<Mapping> keep) : slots_(slots), keep_(std::move(keep)) {}
  std::optional<View> latest() const noexcept {
    auto raw = slots_.view_latest();
    if (!raw) return std::nullopt;
    return View{*raw};
  }
  /// Copies the latest value (for readers that keep it longer than a few frames).
  std::optional<SampleInfo> copy_latest(T& out) const noexcept {
    return slots_.read(std::span(reinterpret_cast<std::byte*>(&out), sizeof(T)));
  }
  std::uint64_t version() const noexcept { return slots_.latest_version(); }
  bool wait_newer(std::uint64_t after, core::Nanoseconds timeout) const noexcept {
    return slots_.wait_newer(after, timeout);
  }

 private:
  EntrySlots slots_;
  std::shared_ptr<Mapping> keep_;
};

/// The one writer of a board. Creating it creates the segment, or takes over
/// the segment a dead writer left (its values stay readable meanwhile).
class BoardWriter {
 public:
  BoardWriter(const BoardName& name, const BoardLayout& layout);
  ~BoardWriter();
  BoardWriter(BoardWriter&&) noexcept;
  BoardWriter& operator=(BoardWriter&&) noexcept;

  template <Representation T>
  EntryWriter<T> latest(std::string_view entry) {
    return EntryWriter<T>(slots_for(entry, describe<T>(), format::EntryKind::latest), mapping_);
  }
  template <Representation T>
  RingWriter<T> ring(std::string_view entry) {
    return RingWriter<T>(slots_for(entry, describe<T>(), format::EntryKind::ring), mapping_);
  }

  /// A sign of life for readers; process loops call it every cycle.
  void heartbeat() noexcept;
  /// True when this writer took over a board that an earlier writer left.
  bool took_over() const noexcept { return took_over_; }
  const BoardName& name() const noexcept { return name_; }

 private:
  EntrySlots slots_for(std::string_view entry, const TypeInfo& type, format::EntryKind kind);
  BoardName name_;
  std::shared_ptr<Mapping> mapping_;
  bool took_over_ = false;
};

/// One entry as a generic tool sees it: from the segment's own schema.
struct EntryDescription {
  std::string name;
  TypeInfo type;
  format::EntryKind kind;
  std::uint32_t slots;
  std::uint64_t version;
  SampleInfo last;  // of the latest version (version 0: nothing yet)
};

class BoardReader {
 public:
  /// Opens a board whose layout must match `expected`; throws BoardNotFound
  /// or LayoutMismatch (naming both hashes).
  static BoardReader open(const BoardName& name, const BoardLayout& expected);
  /// Waits for the board to appear (a reader may start before its writer).
  static std::optional<BoardReader> wait_open(const BoardName& name, const BoardLayout& expected,
                                              core::Nanoseconds timeout);
  /// nullopt while the board does not exist (its writer has not started):
  /// for a reader that tries again on its next cycle. Throws like open()
  /// for a board that exists but does not fit.
  static std::optional<BoardReader> try_open(const BoardName& name, const BoardLayout& expected) {
    return wait_open(name, expected, 0);
  }
  /// Opens any board from the schema stored in it: for tools, and for a
  /// reader that knows only the entries it reads (each typed entry access
  /// still checks that entry's type hash).
  static BoardReader open_any(const BoardName& name);
  static std::optional<BoardReader> wait_open_any(const BoardName& name,
                                                  core::Nanoseconds timeout);
  static std::optional<BoardReader> try_open_any(const BoardName& name) { return wait_open_any(name, 0); }

  template <Representation T>
  EntryReader<T> latest(std::string_view entry) const {
    return EntryReader<T>(slots_for(entry, describe<T>(), format::EntryKind::latest), mapping_);
  }
  template <Representation T>
  RingReader<T> ring(std::string_view entry) const {
    return RingReader<T>(slots_for(entry, describe<T>(), format::EntryKind::ring), mapping_);
  }

  /// Writer liveness; stale when its heartbeat is older than stale_after.
  WriterStatus writer_status(core::Nanoseconds stale_after = core::kNanosPerSecond) const;

  // --- generic access from the stored schema ---
  const nlohmann::json& schema() const;
  std::uint64_t schema_hash() const;
  std::vector<EntryDescription> entries() const;
  /// The latest value of an entry decoded to JSON; nullopt if never written.
  /// Throws BoardError for an unknown entry name.
  std::optional<std::pair<nlohmann::json, SampleInfo>> read_json(std::string_view entry) const;
  /// Untyped entry access, e.g. for `slat-inspect echo`.
  EntrySlots raw_slots(std::string_view entry) const;
  const BoardName& name() const noexcept { return name_; }
  /// True when the segment under this name is no longer the one mapped here
  /// (it was removed or made anew): reopen to follow the new one.
  bool replaced() const;

 private:
  BoardReader(BoardName name, std::shared_ptr<Mapping> mapping);
  EntrySlots slots_for(std::string_view entry, const TypeInfo& type, format::EntryKind kind) const;
  BoardName name_;
  std::shared_ptr<Mapping> mapping_;
};

/// Removes a board's segment. Readers that have it mapped keep their mapping.
bool remove_board(const BoardName& name);

/// Liveness of a process by pid and its kernel start time (0: do not check).
bool process_alive(std::int32_t pid, std::uint64_t start_ticks);
/// The kernel's start time of a process (/proc/PID/stat field 22); 0 if unknown.
std::uint64_t process_start_ticks(std::int32_t pid);

}  // namespace slat::shm
