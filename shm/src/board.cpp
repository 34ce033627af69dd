#include "slat/shm/board.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <boost/interprocess/mapped_region.hpp>
#include <boost/interprocess/shared_memory_object.hpp>
#include <boost/version.hpp>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

namespace slat::shm {

namespace bip = boost::interprocess;
using format::EntryKind;
using format::EntryRecord;
using format::SegmentHeader;

namespace {

// Boost.Interprocess keeps POSIX shared memory here on Linux; we need the
// path for one thing Boost has no call for: publishing a fully initialised
// segment under its name atomically (link(2) fails if the name exists).
std::string shm_path(const std::string& segment) { return "/dev/shm/" + segment; }

std::string hex(std::uint64_t value) {
  char buf[19];
  std::snprintf(buf, sizeof buf, "0x%016llx", static_cast<unsigned long long>(value));
  return buf;
}

const char* kind_name(EntryKind kind) { return kind == EntryKind::ring ? "ring" : "latest"; }

std::optional<EntryKind> kind_from_name(const std::string& name) {
  if (name == "latest") return EntryKind::latest;
  if (name == "ring") return EntryKind::ring;
  return std::nullopt;
}

}  // namespace

// ---------------------------------------------------------------- layout ---

BoardLayout::BoardLayout(std::string kind) : kind_(std::move(kind)) {
  if (!is_valid_name_part(kind_)) throw BoardError("bad board kind '" + kind_ + "'");
}

BoardLayout& BoardLayout::add(std::string name, TypeInfo type, EntryKind kind,
                              std::uint32_t slots) {
  if (name.empty() || name.size() > format::kMaxNameLength) {
    throw BoardError("board " + kind_ + ": entry name '" + name + "' must have 1 to " +
                     std::to_string(format::kMaxNameLength) + " characters");
  }
  for (const auto& e : entries_) {
    if (e.name == name) throw BoardError("board " + kind_ + ": entry '" + name + "' declared twice");
  }
  if (entries_.size() == format::kMaxEntries) {
    throw BoardError("board " + kind_ + ": more than " + std::to_string(format::kMaxEntries) +
                     " entries");
  }
  if (slots < 2) throw BoardError("board " + kind_ + ": entry '" + name + "' needs at least 2 slots");
  entries_.push_back(EntrySpec{std::move(name), std::move(type), kind, slots});
  schema_text_.clear();
  return *this;
}

const std::string& BoardLayout::schema_text() const {
  if (schema_text_.empty()) {
    nlohmann::json entries = nlohmann::json::array();
    for (const auto& e : entries_) {
      auto j = to_json(e.type);
      j["name"] = e.name;
      j["kind"] = kind_name(e.kind);
      j["slots"] = e.slots;
      entries.push_back(std::move(j));
    }
    schema_text_ = nlohmann::json{{"board", kind_},
                                  {"layout_version", format::kLayoutVersion},
                                  {"entries", entries}}
                       .dump();
  }
  return schema_text_;
}

std::uint64_t BoardLayout::schema_hash() const { return fnv1a64(schema_text()); }

// --------------------------------------------------------------- mapping ---

/// A mapped segment and what is known about its layout.
class Mapping {
 public:
  bip::shared_memory_object shm;
  bip::mapped_region region;
  std::string segment;
  ino_t inode = 0;
  nlohmann::json schema;  // parsed from the segment (readers) or the layout (writer)

  std::byte* base() const { return static_cast<std::byte*>(region.get_address()); }
  SegmentHeader& header() const { return *reinterpret_cast<SegmentHeader*>(base()); }

  const EntryRecord* find(std::string_view entry) const {
    const auto& h = header();
    for (std::uint32_t i = 0; i < h.entry_count; ++i) {
      if (entry == h.entries[i].name) return &h.entries[i];
    }
    return nullptr;
  }

  EntrySlots slots(const EntryRecord& r) const {
    return EntrySlots(base() + r.offset, r.payload_size, r.slot_stride, r.slot_count);
  }

  void read_inode() {
    struct stat st {};
    if (fstat(shm.get_mapping_handle().handle, &st) == 0) inode = st.st_ino;
  }
};

namespace {

std::uint64_t layout_size(const BoardLayout& layout, std::vector<EntryRecord>& records,
                          std::uint64_t& schema_offset) {
  schema_offset = format::align_up(sizeof(SegmentHeader));
  std::uint64_t offset = schema_offset + format::align_up(layout.schema_text().size() + 1);
  records.clear();
  for (const auto& e : layout.entries()) {
    EntryRecord r{};
    std::strncpy(r.name, e.name.c_str(), format::kMaxNameLength);
    r.offset = offset;
    r.payload_size = e.type.size;
    r.slot_stride = EntrySlots::stride(e.type.size);
    r.slot_count = e.slots;
    r.kind = e.kind;
    r.type_hash = type_hash(e.type);
    records.push_back(r);
    offset += EntrySlots::footprint(e.type.size, e.slots);
  }
  return offset;
}

// Checks everything a reader relies on before it touches any entry, so that
// a segment of another format is refused and never reinterpreted.
void validate(const Mapping& m) {
  const std::string& seg = m.segment;
  if (m.region.get_size() < sizeof(SegmentHeader)) {
    throw LayoutMismatch("board " + seg + ": segment of " + std::to_string(m.region.get_size()) +
                         " bytes is too small to be a slat board");
  }
  const auto& h = m.header();
  if (std::memcmp(h.magic, format::kMagic, sizeof h.magic) != 0) {
    throw LayoutMismatch("board " + seg + ": not a slat board (bad magic)");
  }
  if (h.layout_version != format::kLayoutVersion) {
    throw LayoutMismatch("board " + seg + ": segment layout version " +
                         std::to_string(h.layout_version) + ", this program uses " +
                         std::to_string(format::kLayoutVersion));
  }
  if (h.boost_version != BOOST_VERSION) {
    throw LayoutMismatch("board " + seg + ": written with Boost " + std::to_string(h.boost_version) +
                         ", this program uses " + std::to_string(BOOST_VERSION));
  }
  const std::uint64_t size = m.region.get_size();
  if (h.total_size > size || h.schema_offset + h.schema_size > size ||
      h.entry_count > format::kMaxEntries) {
    throw LayoutMismatch("board " + seg + ": header describes more than the segment holds");
  }
  for (std::uint32_t i = 0; i < h.entry_count; ++i) {
    const auto& r = h.entries[i];
    if (r.slot_count < 2 || r.slot_stride < EntrySlots::stride(r.payload_size) ||
        r.offset + EntrySlots::footprint(r.payload_size, r.slot_count) > h.total_size ||
        r.name[format::kMaxNameLength] != '\0') {
      throw LayoutMismatch("board " + seg + ": entry " + std::to_string(i) +
                           " lies outside the segment");
    }
  }
}

std::shared_ptr<Mapping> map_existing(const std::string& segment) {
  auto m = std::make_shared<Mapping>();
  m->segment = segment;
  try {
    m->shm = bip::shared_memory_object(bip::open_only, segment.c_str(), bip::read_write);
    bip::offset_t size = 0;
    if (!m->shm.get_size(size) || size <= 0) {
      throw LayoutMismatch("board " + segment + ": empty segment");
    }
    m->region = bip::mapped_region(m->shm, bip::read_write);
  } catch (const bip::interprocess_exception& e) {
    if (e.get_error_code() == bip::not_found_error) {
      throw BoardNotFound("board " + segment + " does not exist");
    }
    throw BoardError("board " + segment + ": cannot open: " + e.what());
  }
  m->read_inode();
  validate(*m);
  return m;
}

void check_schema(const Mapping& m, const BoardLayout& expected) {
  const auto found = m.header().schema_hash;
  if (found != expected.schema_hash()) {
    throw LayoutMismatch("board " + m.segment + " holds schema " + hex(found) +
                         " but this program expects schema " + hex(expected.schema_hash()) +
                         " (built from another version?); remove it with `slat-inspect clean` "
                         "once its writer is stopped");
  }
}

nlohmann::json stored_schema(const Mapping& m) {
  const auto& h = m.header();
  const auto* text = reinterpret_cast<const char*>(m.base() + h.schema_offset);
  try {
    return nlohmann::json::parse(std::string_view(text, strnlen(text, h.schema_size)));
  } catch (const nlohmann::json::exception& e) {
    throw LayoutMismatch("board " + m.segment + ": stored schema unreadable: " + e.what());
  }
}

// Creates the segment under a private name, fills it completely, then links
// it under its real name: nobody ever sees a half-initialised board.
std::shared_ptr<Mapping> create_new(const std::string& segment, const BoardLayout& layout) {
  std::vector<EntryRecord> records;
  std::uint64_t schema_offset = 0;
  const std::uint64_t total = layout_size(layout, records, schema_offset);
  const std::string temp = segment + ".new." + std::to_string(getpid());
  bip::shared_memory_object::remove(temp.c_str());

  auto m = std::make_shared<Mapping>();
  m->segment = segment;
  bip::permissions owner_only;
  owner_only.set_permissions(0600);
  m->shm = bip::shared_memory_object(bip::create_only, temp.c_str(), bip::read_write, owner_only);
  m->shm.truncate(static_cast<bip::offset_t>(total));
  m->region = bip::mapped_region(m->shm, bip::read_write);
  std::memset(m->base(), 0, total);

  auto& h = m->header();
  std::memcpy(h.magic, format::kMagic, sizeof h.magic);
  h.layout_version = format::kLayoutVersion;
  h.boost_version = BOOST_VERSION;
  h.schema_hash = layout.schema_hash();
  h.total_size = total;
  h.schema_offset = schema_offset;
  h.schema_size = layout.schema_text().size() + 1;
  h.entry_count = static_cast<std::uint32_t>(records.size());
  std::memcpy(m->base() + schema_offset, layout.schema_text().c_str(), h.schema_size);
  for (std::size_t i = 0; i < records.size(); ++i) h.entries[i] = records[i];

  const bool linked = ::link(shm_path(temp).c_str(), shm_path(segment).c_str()) == 0;
  const int link_errno = errno;
  bip::shared_memory_object::remove(temp.c_str());
  if (!linked) {
    if (link_errno == EEXIST) return nullptr;  // someone else created it first
    throw BoardError("board " + segment + ": cannot publish segment: " + std::strerror(link_errno));
  }
  m->read_inode();
  return m;
}

void claim(Mapping& m) {
  auto& h = m.header();
  const std::int32_t me = getpid();
  const std::uint64_t my_ticks = process_start_ticks(me);
  std::int32_t current = h.writer_pid.load();
  const std::uint64_t current_ticks = h.writer_start_ticks.load();
  if (current != 0 && process_alive(current, current_ticks)) {
    throw WriterConflict("board " + m.segment + " already has a live writer (pid " +
                         std::to_string(current) + ")");
  }
  if (!h.writer_pid.compare_exchange_strong(current, me)) {
    throw WriterConflict("board " + m.segment + ": another process took it at the same time");
  }
  h.writer_start_ticks.store(my_ticks);
  h.writer_claimed_ns.store(core::monotonic_ns());
  h.heartbeat_ns.store(core::monotonic_ns());
  h.writer_generation.fetch_add(1);
}

EntrySlots typed_slots(const Mapping& m, std::string_view entry, const TypeInfo& type,
                       EntryKind kind) {
  const auto* r = m.find(entry);
  if (!r) throw BoardError("board " + m.segment + " has no entry '" + std::string(entry) + "'");
  if (r->payload_size != type.size || r->kind != kind || r->type_hash != type_hash(type)) {
    throw LayoutMismatch("board " + m.segment + ": entry '" + std::string(entry) + "' holds " +
                         std::to_string(r->payload_size) + " bytes as " + kind_name(r->kind) + " (type hash " +
                         hex(r->type_hash) + "), asked for " + type.name + " (" +
                         std::to_string(type.size) + " bytes, type hash " + hex(type_hash(type)) +
                         ") as " + kind_name(kind));
  }
  return m.slots(*r);
}

}  // namespace

// ---------------------------------------------------------------- writer ---

BoardWriter::BoardWriter(const BoardName& name, const BoardLayout& layout) : name_(name) {
  if (name.board != layout.kind()) {
    throw BoardError("board " + name.segment() + " written with the layout of '" + layout.kind() +
                     "'");
  }
  const std::string segment = name.segment();
  for (int attempt = 0; attempt < 5 && !mapping_; ++attempt) {
    try {
      mapping_ = map_existing(segment);
      check_schema(*mapping_, layout);
      took_over_ = true;
    } catch (const BoardNotFound&) {
      mapping_ = create_new(segment, layout);
    }
  }
  if (!mapping_) throw BoardError("board " + segment + ": could not create or open it");
  mapping_->schema = nlohmann::json::parse(layout.schema_text());
  claim(*mapping_);
}

BoardWriter::~BoardWriter() {
  if (!mapping_) return;
  // Mark a clean stop: readers see "no writer" rather than a dead one.
  std::int32_t me = getpid();
  mapping_->header().writer_pid.compare_exchange_strong(me, 0);
}

BoardWriter::BoardWriter(BoardWriter&&) noexcept = default;
BoardWriter& BoardWriter::operator=(BoardWriter&&) noexcept = default;

void BoardWriter::heartbeat() noexcept {
  mapping_->header().heartbeat_ns.store(core::monotonic_ns(), std::memory_order_relaxed);
}

EntrySlots BoardWriter::slots_for(std::string_view entry, const TypeInfo& type, EntryKind kind) {
  auto slots = typed_slots(*mapping_, entry, type, kind);
  slots.beat_on_commit(&mapping_->header().heartbeat_ns);
  return slots;
}

// ---------------------------------------------------------------- reader ---

BoardReader::BoardReader(BoardName name, std::shared_ptr<Mapping> mapping)
    : name_(std::move(name)), mapping_(std::move(mapping)) {}

BoardReader BoardReader::open(const BoardName& name, const BoardLayout& expected) {
  auto m = map_existing(name.segment());
  check_schema(*m, expected);
  m->schema = stored_schema(*m);
  return BoardReader(name, std::move(m));
}

namespace {
// A segment cannot be waited on before it exists; poll its name.
template <class Open>
std::optional<BoardReader> poll_open(const Open& open, core::Nanoseconds timeout) {
  const core::Nanoseconds deadline = core::monotonic_ns() + timeout;
  while (true) {
    try {
      return open();
    } catch (const BoardNotFound&) {
      if (core::monotonic_ns() >= deadline) return std::nullopt;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
}
}  // namespace

std::optional<BoardReader> BoardReader::wait_open(const BoardName& name,
                                                  const BoardLayout& expected,
                                                  core::Nanoseconds timeout) {
  return poll_open([&] { return open(name, expected); }, timeout);
}

std::optional<BoardReader> BoardReader::wait_open_any(const BoardName& name,
                                                      core::Nanoseconds timeout) {
  return poll_open([&] { return open_any(name); }, timeout);
}

BoardReader BoardReader::open_any(const BoardName& name) {
  auto m = map_existing(name.segment());
  m->schema = stored_schema(*m);
  return BoardReader(name, std::move(m));
}

WriterStatus BoardReader::writer_status(core::Nanoseconds stale_after) const {
  const auto& h = mapping_->header();
  WriterStatus s;
  s.pid = h.writer_pid.load();
  s.alive = s.pid != 0 && process_alive(s.pid, h.writer_start_ticks.load());
  s.heartbeat_age_s = core::to_seconds(core::monotonic_ns() - h.heartbeat_ns.load());
  s.stale = !s.alive || s.heartbeat_age_s > core::to_seconds(stale_after);
  s.generation = h.writer_generation.load();
  return s;
}

const nlohmann::json& BoardReader::schema() const { return mapping_->schema; }
std::uint64_t BoardReader::schema_hash() const { return mapping_->header().schema_hash; }

std::vector<EntryDescription> BoardReader::entries() const {
  std::vector<EntryDescription> out;
  const auto& stored = mapping_->schema.at("entries");
  for (const auto& j : stored) {
    const auto name = j.at("name").get<std::string>();
    const auto* r = mapping_->find(name);
    const auto kind = kind_from_name(j.at("kind").get<std::string>());
    if (!r || !kind) throw LayoutMismatch("board " + mapping_->segment + ": schema and entry table disagree on '" + name + "'");
    EntryDescription d{name, type_info_from_json(j), *kind, r->slot_count, 0, {}};
    if (d.type.size != r->payload_size) {
      throw LayoutMismatch("board " + mapping_->segment + ": schema and entry table disagree on the size of '" + name + "'");
    }
    const auto slots = mapping_->slots(*r);
    d.version = slots.latest_version();
    if (auto view = slots.view_latest()) d.last = view->info;
    out.push_back(std::move(d));
  }
  return out;
}

std::optional<std::pair<nlohmann::json, SampleInfo>> BoardReader::read_json(
    std::string_view entry) const {
  for (const auto& d : entries()) {
    if (d.name != entry) continue;
    std::vector<std::byte> bytes(d.type.size);
    const auto info = raw_slots(entry).read(bytes);
    if (!info) return std::nullopt;
    return std::pair{decode(d.type.fields, bytes), *info};
  }
  throw BoardError("board " + mapping_->segment + " has no entry '" + std::string(entry) + "'");
}

EntrySlots BoardReader::raw_slots(std::string_view entry) const {
  const auto* r = mapping_->find(entry);
  if (!r) throw BoardError("board " + mapping_->segment + " has no entry '" + std::string(entry) + "'");
  return mapping_->slots(*r);
}

EntrySlots BoardReader::slots_for(std::string_view entry, const TypeInfo& type,
                                  EntryKind kind) const {
  return typed_slots(*mapping_, entry, type, kind);
}

bool BoardReader::replaced() const {
  struct stat st {};
  if (stat(shm_path(mapping_->segment).c_str(), &st) != 0) return true;
  return st.st_ino != mapping_->inode;
}

// ----------------------------------------------------------------- misc ---

bool remove_board(const BoardName& name) {
  return bip::shared_memory_object::remove(name.segment().c_str());
}

namespace {
struct ProcStat {
  char state = '?';
  std::uint64_t start_ticks = 0;
};

std::optional<ProcStat> read_proc_stat(std::int32_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!in || !std::getline(in, line)) return std::nullopt;
  // The command name (field 2) may hold spaces and parentheses: skip to its end.
  const auto close = line.rfind(')');
  if (close == std::string::npos) return std::nullopt;
  std::istringstream rest(line.substr(close + 1));
  ProcStat s;
  rest >> s.state;  // field 3
  std::string skip;
  for (int field = 4; field < 22; ++field) rest >> skip;
  rest >> s.start_ticks;  // field 22
  return s;
}
}  // namespace

std::uint64_t process_start_ticks(std::int32_t pid) {
  const auto s = read_proc_stat(pid);
  return s ? s->start_ticks : 0;
}

bool process_alive(std::int32_t pid, std::uint64_t start_ticks) {
  if (pid <= 0) return false;
  if (kill(pid, 0) != 0 && errno != EPERM) return false;
  const auto s = read_proc_stat(pid);
  if (!s) return false;
  if (s->state == 'Z' || s->state == 'X') return false;  // dead, not yet reaped
  return start_ticks == 0 || s->start_ticks == start_ticks;
}

}  // namespace slat::shm
