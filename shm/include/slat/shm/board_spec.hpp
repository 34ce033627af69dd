#pragma once
// A board declared once: its kind and its entries (name, type, latest or
// ring). Its layout, its writer, its readers and its schema all come from
// this one declaration:
//
//   using MotionBoard = shm::BoardSpec<"motion",
//       shm::Latest<"state", MotionState>,
//       shm::Ring<"upper", CameraImage, 4>>;
//
//   shm::Writer<MotionBoard> out(name);   out.write<"state">(state, stamp);
//   shm::Reader<MotionBoard> in(name);    if (auto s = in.read<"state">()) ...
//
// An entry name the board does not declare, or a value of another type, is a
// compile error rather than a string that fails to match at run time.
#include <algorithm>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>

#include "slat/shm/board.hpp"

namespace slat::shm {

/// A string usable as a template argument: board kinds and entry names.
template <std::size_t N>
struct Name {
  char chars[N]{};
  constexpr Name(const char (&text)[N]) { std::copy_n(text, N, chars); }  // NOLINT: implicit by design
  constexpr std::string_view view() const { return {chars, N - 1}; }
};

/// A small entry that readers copy: the latest complete value.
template <Name EntryName, Representation T>
struct Latest {
  using Type = T;
  using WriterType = EntryWriter<T>;
  using ReaderType = EntryReader<T>;
  static constexpr std::string_view name = EntryName.view();
  static constexpr format::EntryKind kind = format::EntryKind::latest;
  static constexpr std::uint32_t slots = BoardLayout::kLatestSlots;
};

/// A large entry (camera images) that readers use in place: a ring of
/// `Slots` slots, each valid for Slots - 1 further writes.
template <Name EntryName, Representation T, std::uint32_t Slots>
struct Ring {
  static_assert(Slots >= 2, "a ring needs at least two slots");
  using Type = T;
  using WriterType = RingWriter<T>;
  using ReaderType = RingReader<T>;
  static constexpr std::string_view name = EntryName.view();
  static constexpr format::EntryKind kind = format::EntryKind::ring;
  static constexpr std::uint32_t slots = Slots;
};

namespace detail {

/// The entries of a board or of a part of one, by name.
template <class... Entries>
struct EntryTable {
  static_assert(sizeof...(Entries) <= format::kMaxEntries, "too many entries for one board");
  using EntryList = std::tuple<Entries...>;

  /// The position of entry `EntryName`; a board without it does not compile.
  template <Name EntryName>
  static constexpr std::size_t index_of() {
    constexpr std::size_t found = find(EntryName.view());
    static_assert(found < sizeof...(Entries), "this board declares no entry of that name");
    return found;
  }
  template <Name EntryName>
  using Entry = std::tuple_element_t<index_of<EntryName>(), EntryList>;

 private:
  static constexpr std::size_t find(std::string_view entry) {
    std::size_t i = 0;
    for (const auto name : {Entries::name...}) {
      if (name == entry) return i;
      ++i;
    }
    return i;
  }
};

}  // namespace detail

/// A whole board: what its one writer creates and its readers open.
template <Name Kind, class... Entries>
struct BoardSpec : detail::EntryTable<Entries...> {
  static constexpr std::string_view kind = Kind.view();
  static constexpr bool partial = false;

  /// The layout as stored in the segment (computed once).
  static const BoardLayout& layout() {
    static const BoardLayout made = [] {
      BoardLayout l{std::string(kind)};
      (add<Entries>(l), ...);
      return l;
    }();
    return made;
  }

 private:
  template <class E>
  static void add(BoardLayout& l) {
    if constexpr (E::kind == format::EntryKind::ring) {
      l.template ring<typename E::Type>(std::string(E::name), E::slots);
    } else {
      l.template latest<typename E::Type>(std::string(E::name));
    }
  }
};

/// Some entries of a board that is declared where its reader cannot see it
/// (a module below its writer: motion reads behavior's request). A reader of
/// a part opens the board from its stored schema and checks each entry's
/// type; the whole board's declaration holds the same entry types.
template <Name Kind, class... Entries>
struct BoardPart : detail::EntryTable<Entries...> {
  static constexpr std::string_view kind = Kind.view();
  static constexpr bool partial = true;
};

/// A board that extends another: its entries and then `More` (the entries
/// every process keeps on its own board are added so, runtime/board.hpp).
template <class Spec, class... More>
struct Extend;
template <Name Kind, class... Entries, class... More>
struct Extend<BoardSpec<Kind, Entries...>, More...> {
  using type = BoardSpec<Kind, Entries..., More...>;
};

namespace detail {
template <class Tuple>
struct Handles;
template <class... Entries>
struct Handles<std::tuple<Entries...>> {
  using Writers = std::tuple<typename Entries::WriterType...>;
  using Readers = std::tuple<typename Entries::ReaderType...>;
};
}  // namespace detail

/// The one writer of a board of kind Spec. It stays where it was made (the
/// process runtime keeps a pointer to it for its heartbeat).
template <class Spec>
class Writer {
 public:
  explicit Writer(const BoardName& name) : board_(name, Spec::layout()) {
    open(std::make_index_sequence<std::tuple_size_v<typename Spec::EntryList>>{});
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Writes the latest value of a `Latest` entry.
  template <Name EntryName>
  void write(const typename Spec::template Entry<EntryName>::Type& value, core::Nanoseconds stamp_ns) noexcept {
    static_assert(Spec::template Entry<EntryName>::kind == format::EntryKind::latest,
                  "a ring entry is written in place: entry<NAME>().begin() / commit()");
    entry<EntryName>().write(value, stamp_ns);
  }
  /// The entry's own writer (a ring's begin() and commit()).
  template <Name EntryName>
  auto& entry() noexcept {
    return std::get<Spec::template index_of<EntryName>()>(entries_);
  }
  template <Name EntryName>
  std::uint64_t version() const noexcept {
    return std::get<Spec::template index_of<EntryName>()>(entries_).version();
  }

  BoardWriter& board() noexcept { return board_; }
  const BoardName& name() const noexcept { return board_.name(); }

 private:
  template <std::size_t... I>
  void open(std::index_sequence<I...>) {
    ((std::get<I>(entries_) = open_entry<std::tuple_element_t<I, typename Spec::EntryList>>()), ...);
  }
  template <class E>
  typename E::WriterType open_entry() {
    if constexpr (E::kind == format::EntryKind::ring) {
      return board_.template ring<typename E::Type>(E::name);
    } else {
      return board_.template latest<typename E::Type>(E::name);
    }
  }

  BoardWriter board_;
  typename detail::Handles<typename Spec::EntryList>::Writers entries_;
};

/// A reader of a board (or part of one) another process writes. It opens the board lazily:
/// while the board does not exist (its writer has not started, or never
/// will) reads give nothing, and the first read after it appears opens it.
/// A board of another layout is an error (LayoutMismatch) when found.
template <class Spec>
class Reader {
 public:
  explicit Reader(BoardName name) : name_(std::move(name)) {}

  /// True once the board is open (it tries to open it now if it is not).
  bool open() { return wait_open(0); }
  /// Waits at most `timeout` for the board to appear.
  bool wait_open(core::Nanoseconds timeout) {
    if (board_) return true;
    if constexpr (Spec::partial) {
      attach(BoardReader::wait_open_any(name_, timeout));
    } else {
      attach(BoardReader::wait_open(name_, Spec::layout(), timeout));
    }
    return board_.has_value();
  }
  /// Forgets the board, so that the next read opens whatever segment holds
  /// its name now (a writer that was replaced rather than taken over).
  void close() { board_.reset(); }

  /// The latest value of a `Latest` entry; nullopt while there is none.
  template <Name EntryName>
  auto read() -> std::optional<Sample<typename Spec::template Entry<EntryName>::Type>> {
    if (!open()) return std::nullopt;
    return entry<EntryName>().read();
  }
  /// The same into a value the caller keeps (no second copy of a large one).
  template <Name EntryName>
  std::optional<SampleInfo> read(typename Spec::template Entry<EntryName>::Type& out) {
    if (!open()) return std::nullopt;
    return entry<EntryName>().read(out);
  }
  /// The entry's own reader (rings: latest(), wait_newer()); the board must be open.
  template <Name EntryName>
  const auto& entry() const {
    if (!board_) throw BoardNotFound("board " + name_.segment() + " is not open");
    return std::get<Spec::template index_of<EntryName>()>(entries_);
  }

  const BoardName& name() const noexcept { return name_; }
  /// The open board (writer status, generic access); nullptr while closed.
  const BoardReader* board() const noexcept { return board_ ? &*board_ : nullptr; }

 private:
  void attach(std::optional<BoardReader> board) {
    if (!board) return;
    board_ = std::move(board);
    open_entries(std::make_index_sequence<std::tuple_size_v<typename Spec::EntryList>>{});
  }
  template <std::size_t... I>
  void open_entries(std::index_sequence<I...>) {
    ((std::get<I>(entries_) = open_entry<std::tuple_element_t<I, typename Spec::EntryList>>()), ...);
  }
  template <class E>
  typename E::ReaderType open_entry() const {
    if constexpr (E::kind == format::EntryKind::ring) {
      return board_->template ring<typename E::Type>(E::name);
    } else {
      return board_->template latest<typename E::Type>(E::name);
    }
  }

  BoardName name_;
  std::optional<BoardReader> board_;
  typename detail::Handles<typename Spec::EntryList>::Readers entries_;
};

}  // namespace slat::shm
