// slat-inspect echo BOARD/ENTRY[.field]: every new version as it arrives.
//
// Starts with the version present now (unless --new), then prints each newer
// one. A writer faster than the terminal skips versions: the version numbers
// show the gaps. Waits in short slices so that SIGINT ends it promptly.
#include <iostream>

#include "commands.hpp"
#include "target.hpp"
#include "value.hpp"

namespace slat::inspect {

namespace {

class Echo {
 public:
  Echo(const CommonOptions& common, const EchoOptions& options)
      : common_(common),
        options_(options),
        target_(parse_target(options.target, common.ns, EntryPart::required)),
        reader_(open_board(target_.board)),
        entry_(find_entry(reader_, target_.entry)),
        slots_(reader_.raw_slots(entry_.name)),
        bytes_(entry_.type.size) {
    check_path(entry_, target_.path, "entry '" + entry_.name + "' of board " +
                                         reader_.name().segment());
    if (options.new_only) last_ = slots_.latest_version();
  }

  int run() {
    core::Nanoseconds last_progress = core::monotonic_ns();
    while (!stop_requested() && (options_.count == 0 || printed_ < options_.count)) {
      if (slots_.wait_newer(last_, kWaitSlice) && print_latest()) {
        last_progress = core::monotonic_ns();
        continue;
      }
      if (timed_out(last_progress)) return report_timeout();
      follow_replacement();
    }
    return 0;
  }

 private:
  bool print_latest() {
    const auto info = slots_.read(bytes_);
    if (!info || info->version <= last_) return false;
    last_ = info->version;
    const auto reading = make_reading(reader_, entry_, target_, info, bytes_);
    if (common_.json) {
      std::cout << to_json(reading).dump() << '\n';
    } else {
      print_text(std::cout, reading);
      std::cout << "---\n";
    }
    std::cout.flush();
    ++printed_;
    return true;
  }

  bool timed_out(core::Nanoseconds last_progress) const {
    return options_.timeout_s &&
           core::monotonic_ns() - last_progress > core::from_seconds(*options_.timeout_s);
  }

  int report_timeout() const {
    std::cerr << "slat-inspect: no new version of " << reader_.name().segment() << "/"
              << entry_.name << " within " << *options_.timeout_s << " s (" << printed_
              << " printed)\n";
    return kExitNotFound;
  }

  // A board removed and made anew (same layout or not): follow the new segment.
  void follow_replacement() {
    if (!reader_.replaced()) return;
    try {
      auto reader = shm::BoardReader::open_any(target_.board);
      auto entry = find_entry(reader, target_.entry);
      check_path(entry, target_.path, "entry '" + entry.name + "' of board " +
                                          reader.name().segment());
      reader_ = std::move(reader);
      entry_ = std::move(entry);
      slots_ = reader_.raw_slots(entry_.name);
      bytes_.assign(entry_.type.size, std::byte{0});
      last_ = 0;
    } catch (const std::exception&) {
      // Not back yet, or back without this entry: keep waiting.
    }
  }

  const CommonOptions& common_;
  const EchoOptions& options_;
  Target target_;
  shm::BoardReader reader_;
  shm::EntryDescription entry_;
  shm::EntrySlots slots_;
  std::vector<std::byte> bytes_;
  std::uint64_t last_ = 0;
  std::size_t printed_ = 0;
};

}  // namespace

int run_echo(const CommonOptions& common, const EchoOptions& options) {
  install_stop_handlers();
  Echo echo(common, options);
  return echo.run();
}

}  // namespace slat::inspect
