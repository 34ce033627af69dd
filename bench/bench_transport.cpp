// Blackboard against the usual inter-process transports, on the same payloads
// (64 B, 1 KB, a 640x480 YUV422 image of 614400 B) and the same two processes.
//
//   op/...      cost of one write or read of a board entry, timed one by one,
//               with (or without) another process using the same entry
//   wakeup/...  one-way latency from "the writer starts to publish" to "the
//               reader, blocked until then, has the value in hand"; the
//               writer stamps CLOCK_MONOTONIC into the payload and the reader
//               subtracts it (one clock for the whole host)
//
// Every benchmark reports p50_ns / p99_ns counters (percentiles of the single
// operations or messages); the mean is the benchmark's (manual) time. A
// summary table with the ratios to the blackboard is printed at the end.
//
// The peer process is this program again (fork + exec of /proc/self/exe with
// --peer ...), so that no thread of a DDS participant is ever forked.
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cinttypes>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <tuple>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>


#include "slat/core/time.hpp"
#include "slat/shm/board.hpp"
#ifdef SLAT_BENCH_ICEORYX
#include "iceoryx_endpoint.hpp"
#endif

namespace {

using slat::core::monotonic_ns;
using slat::core::Nanoseconds;
namespace shm = slat::shm;

constexpr std::size_t kSmall = 64;
constexpr std::size_t kMedium = 1024;
constexpr std::size_t kImage = 640 * 480 * 2;  // YUV422
constexpr std::uint32_t kRingSlots = 4;
constexpr Nanoseconds kGapNs = 100'000;  // between two wake-up messages: the reader is asleep again
constexpr Nanoseconds kAckTimeoutNs = 1'000'000'000;

// ---------------------------------------------------------------- payloads

/// Every transport moves exactly Bytes bytes; the first 16 carry a sequence
/// number and the writer's CLOCK_MONOTONIC stamp.
template <std::size_t Bytes>
struct Payload {
  std::uint64_t sequence{};
  std::int64_t stamp_ns{};
  std::array<std::uint8_t, Bytes - 16> bytes{};
  SLAT_REPRESENTATION_NAMED(Payload, "BenchPayload", 1, sequence, stamp_ns, bytes)
};
static_assert(sizeof(Payload<kSmall>) == kSmall && sizeof(Payload<kMedium>) == kMedium &&
              sizeof(Payload<kImage>) == kImage);

/// What the reader sends back after each wake-up: the latency it measured.
struct Ack {
  std::uint64_t sequence{};
  std::int64_t latency_ns{};
  SLAT_REPRESENTATION_NAMED(Ack, "BenchAck", 1, sequence, latency_ns)
};

template <std::size_t N>
constexpr bool kIsRing = N > 4096;

template <std::size_t N>
std::unique_ptr<Payload<N>> make_payload() {
  auto p = std::make_unique<Payload<N>>();
  for (std::size_t i = 0; i < p->bytes.size(); ++i) p->bytes[i] = static_cast<std::uint8_t>(i * 7);
  return p;
}

// ------------------------------------------------------------ stats helpers

struct Percentiles {
  double p50 = 0, p99 = 0, max = 0;
};

Percentiles percentiles(std::vector<Nanoseconds>& v) {
  Percentiles p;
  if (v.empty()) return p;
  auto at = [&](double q) {
    auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1));
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
    return static_cast<double>(v[k]);
  };
  p.p50 = at(0.50);
  p.p99 = at(0.99);
  p.max = static_cast<double>(*std::max_element(v.begin(), v.end()));
  return p;
}

/// p50/p99 of every run, by "transport/size", for the summary table.
std::map<std::string, std::vector<Percentiles>>& results() {
  static std::map<std::string, std::vector<Percentiles>> r;
  return r;
}

double median_of(const std::vector<Percentiles>& runs, double Percentiles::*field) {
  std::vector<double> v;
  for (const auto& r : runs) v.push_back(r.*field);
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

void report(benchmark::State& state, std::vector<Nanoseconds>& samples, const std::string& key,
            std::size_t bytes) {
  const Percentiles p = percentiles(samples);
  state.counters["p50_ns"] = p.p50;
  state.counters["p99_ns"] = p.p99;
  state.counters["max_ns"] = p.max;
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(bytes));
  if (!key.empty()) results()[key].push_back(p);
}

void sleep_ns(Nanoseconds ns) {
  timespec ts{static_cast<time_t>(ns / 1'000'000'000), static_cast<long>(ns % 1'000'000'000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, 0, &ts, &ts) == EINTR) {
  }
}

// ------------------------------------------------------------------- peers

std::string g_self;      // /proc/self/exe
std::string g_ns;        // board namespace of this run: bench<pid>
int g_domain = 0;        // DDS domain of this run
std::string g_partition; // DDS partition of this run
std::set<pid_t> g_peers;
volatile sig_atomic_t g_stop = 0;

shm::BoardName board(const std::string& ns, const std::string& kind) {
  return shm::BoardName{ns, 1, 1, kind};
}

/// Starts this program as a peer process with the given arguments.
pid_t spawn_peer(const std::vector<std::string>& args) {
  std::vector<std::string> all{g_self, "--peer"};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    execv(g_self.c_str(), argv.data());
    _exit(127);
  }
  g_peers.insert(pid);
  return pid;
}

void stop_peer(pid_t pid) {
  if (pid <= 0) return;
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  g_peers.erase(pid);
}

struct PeerGuard {
  pid_t pid = -1;
  ~PeerGuard() { stop_peer(pid); }
};

void remove_boards_of(const std::string& ns) {
  for (const auto& b : shm::list_boards(ns)) shm::remove_board(b);
}

template <std::size_t N>
shm::BoardLayout load_layout() {
  shm::BoardLayout layout("load" + std::to_string(N));
  if constexpr (kIsRing<N>) {
    layout.template ring<Payload<N>>("value", kRingSlots);
  } else {
    layout.template latest<Payload<N>>("value");
  }
  return layout;
}
template <std::size_t N>
shm::BoardLayout ping_layout() {
  shm::BoardLayout layout("ping" + std::to_string(N));
  if constexpr (kIsRing<N>) {
    layout.template ring<Payload<N>>("value", kRingSlots);
  } else {
    layout.template latest<Payload<N>>("value");
  }
  return layout;
}
shm::BoardLayout pong_layout(std::size_t n) {
  shm::BoardLayout layout("pong" + std::to_string(n));
  layout.latest<Ack>("ack");
  return layout;
}

void on_term(int) { g_stop = 1; }

// Peer: reads the load board as fast as it can (a busy reader).
template <std::size_t N>
int peer_spin_read(const std::string& ns) {
  auto reader = shm::BoardReader::wait_open(board(ns, "load" + std::to_string(N)), load_layout<N>(),
                                            5 * slat::core::kNanosPerSecond);
  if (!reader) return 2;
  auto out = make_payload<N>();
  std::uint64_t sum = 0;
  if constexpr (kIsRing<N>) {
    auto in = reader->template ring<Payload<N>>("value");
    while (!g_stop) {
      if (in.copy_latest(*out)) sum += out->sequence;
    }
  } else {
    auto in = reader->template latest<Payload<N>>("value");
    while (!g_stop) {
      if (auto s = in.read()) sum += s->value.sequence;
    }
  }
  benchmark::DoNotOptimize(sum);
  return 0;
}

// Peer: writes the load board: once (rate 0), at rate_hz, or in a tight loop (rate -1).
template <std::size_t N>
int peer_write(const std::string& ns, int rate_hz) {
  shm::BoardWriter writer(board(ns, "load" + std::to_string(N)), load_layout<N>());
  auto value = make_payload<N>();
  const Nanoseconds period = rate_hz > 0 ? 1'000'000'000 / rate_hz : 0;
  auto entry = [&] {
    if constexpr (kIsRing<N>) {
      return writer.template ring<Payload<N>>("value");
    } else {
      return writer.template latest<Payload<N>>("value");
    }
  }();
  auto write_one = [&](std::uint64_t seq) {
    value->sequence = seq;
    value->stamp_ns = monotonic_ns();
    if constexpr (kIsRing<N>) {
      std::memcpy(&entry.begin(), value.get(), N);
      entry.commit(value->stamp_ns);
    } else {
      entry.write(*value, value->stamp_ns);
    }
  };
  std::uint64_t seq = 0;
  write_one(++seq);
  while (!g_stop) {
    if (rate_hz == 0) {
      sleep_ns(10'000'000);
    } else {
      if (period > 0) sleep_ns(period);
      write_one(++seq);
    }
  }
  return 0;
}

// Peer: the reader of the wake-up benchmark. Blocks in wait_newer on the ping
// board, takes the value (copy or zero-copy view), measures the latency from
// the stamp in the payload and answers on its own pong board.
template <std::size_t N>
int peer_board_echo(const std::string& ns, bool view) {
  auto reader = shm::BoardReader::wait_open(board(ns, "ping" + std::to_string(N)), ping_layout<N>(),
                                            5 * slat::core::kNanosPerSecond);
  if (!reader) return 2;
  shm::BoardWriter pong(board(ns, "pong" + std::to_string(N)), pong_layout(N));
  auto ack_out = pong.latest<Ack>("ack");
  auto copy = make_payload<N>();
  std::uint64_t seen = 0;
  auto answer = [&](std::uint64_t seq, Nanoseconds stamp) {
    const Nanoseconds now = monotonic_ns();
    ack_out.write(Ack{seq, now - stamp}, now);
  };
  if constexpr (kIsRing<N>) {
    auto in = reader->template ring<Payload<N>>("value");
    seen = in.version();
    while (!g_stop) {
      if (!in.wait_newer(seen, 100'000'000)) continue;
      if (view) {
        auto v = in.latest();
        if (!v) continue;
        const std::uint64_t seq = (*v)->sequence;
        const Nanoseconds stamp = (*v)->stamp_ns;
        if (!v->valid()) continue;
        seen = v->info().version;
        answer(seq, stamp);
      } else {
        auto s = in.copy_latest(*copy);
        if (!s) continue;
        seen = s->version;
        answer(copy->sequence, copy->stamp_ns);
      }
    }
  } else {
    auto in = reader->template latest<Payload<N>>("value");
    seen = in.version();
    while (!g_stop) {
      if (!in.wait_newer(seen, 100'000'000)) continue;
      auto s = in.read();
      if (!s) continue;
      seen = s->info.version;
      answer(s->value.sequence, s->value.stamp_ns);
    }
  }
  return 0;
}

// ---------------------------------------------------------------- UDS

bool send_all(int fd, const void* data, std::size_t n) {
  const auto* p = static_cast<const std::uint8_t*>(data);
  while (n > 0) {
    const ssize_t k = send(fd, p, n, MSG_NOSIGNAL);
    if (k < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += k;
    n -= static_cast<std::size_t>(k);
  }
  return true;
}
bool recv_all(int fd, void* data, std::size_t n) {
  auto* p = static_cast<std::uint8_t*>(data);
  while (n > 0) {
    const ssize_t k = recv(fd, p, n, 0);
    if (k == 0) return false;
    if (k < 0) {
      if (errno == EINTR && !g_stop) continue;
      return false;
    }
    p += k;
    n -= static_cast<std::size_t>(k);
  }
  return true;
}

template <std::size_t N>
int peer_uds_echo(int fd) {
  auto buffer = make_payload<N>();
  while (!g_stop) {
    if (!recv_all(fd, buffer.get(), N)) break;
    const Nanoseconds now = monotonic_ns();
    const Ack ack{buffer->sequence, now - buffer->stamp_ns};
    if (!send_all(fd, &ack, sizeof ack)) break;
  }
  close(fd);
  return 0;
}

// ------------------------------------------------------------- Fast DDS

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

/// N opaque bytes; CDR little endian encapsulation + the raw bytes.
struct Blob {
  std::vector<std::uint8_t> bytes;
};

class BlobType : public dds::TopicDataType {
 public:
  explicit BlobType(std::uint32_t size) : size_(size) {
    setName(("slat_bench::Blob" + std::to_string(size)).c_str());
    m_typeSize = size + 4;
    m_isGetKeyDefined = false;
    auto_fill_type_object(false);
    auto_fill_type_information(false);
  }
  bool serialize(void* data, rtps::SerializedPayload_t* payload) override {
    const auto& blob = *static_cast<Blob*>(data);
    if (payload->max_size < size_ + 4 || blob.bytes.size() != size_) return false;
    payload->data[0] = 0;
    payload->data[1] = 1;  // CDR_LE
    payload->data[2] = 0;
    payload->data[3] = 0;
    std::memcpy(payload->data + 4, blob.bytes.data(), size_);
    payload->length = size_ + 4;
    payload->encapsulation = CDR_LE;
    return true;
  }
  bool deserialize(rtps::SerializedPayload_t* payload, void* data) override {
    auto& blob = *static_cast<Blob*>(data);
    if (payload->length != size_ + 4) return false;
    blob.bytes.resize(size_);
    std::memcpy(blob.bytes.data(), payload->data + 4, size_);
    return true;
  }
  std::function<std::uint32_t()> getSerializedSizeProvider(void*) override {
    return [s = size_] { return s + 4; };
  }
  void* createData() override { return new Blob{std::vector<std::uint8_t>(size_)}; }
  void deleteData(void* data) override { delete static_cast<Blob*>(data); }
  bool getKey(void*, rtps::InstanceHandle_t*, bool) override { return false; }

 private:
  std::uint32_t size_;
};

/// A participant on the shared-memory transport only, with one writer and one reader.
class DdsEndpoint {
 public:
  DdsEndpoint(std::uint32_t size, const std::string& out_topic, std::uint32_t out_size,
              const std::string& in_topic, std::uint32_t in_size,
              dds::DataReaderListener* listener = nullptr) {
    dds::DomainParticipantQos pqos;
    pqos.name("slat-bench");
    pqos.transport().use_builtin_transports = false;
    auto shm_transport = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
    // The default segment (512 KB) cannot hold one image.
    const std::uint32_t segment = std::max<std::uint32_t>(512 * 1024, 4 * (size + 65536));
    shm_transport->segment_size(segment);
    shm_transport->max_message_size(std::max<std::uint32_t>(65536, size + 65536));
    pqos.transport().user_transports.push_back(shm_transport);
    factory_ = dds::DomainParticipantFactory::get_instance();
    participant_ = factory_->create_participant(static_cast<dds::DomainId_t>(g_domain), pqos);
    if (!participant_) throw std::runtime_error("Fast DDS: no participant");
    out_type_ = dds::TypeSupport(new BlobType(out_size));
    in_type_ = dds::TypeSupport(new BlobType(in_size));
    out_type_.register_type(participant_);
    in_type_.register_type(participant_);
    out_topic_ = participant_->create_topic(out_topic, out_type_.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    in_topic_ = participant_->create_topic(in_topic, in_type_.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    dds::PublisherQos pubqos;
    pubqos.partition().push_back(g_partition.c_str());
    publisher_ = participant_->create_publisher(pubqos);
    dds::SubscriberQos subqos;
    subqos.partition().push_back(g_partition.c_str());
    subscriber_ = participant_->create_subscriber(subqos);
    dds::DataWriterQos wqos = publisher_->get_default_datawriter_qos();
    wqos.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
    wqos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
    wqos.history().depth = 1;
    wqos.durability().kind = dds::VOLATILE_DURABILITY_QOS;
    wqos.data_sharing().off();  // the shared-memory transport, not data-sharing delivery
    writer_ = publisher_->create_datawriter(out_topic_, wqos);
    dds::DataReaderQos rqos = subscriber_->get_default_datareader_qos();
    rqos.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
    rqos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
    rqos.history().depth = 1;
    rqos.durability().kind = dds::VOLATILE_DURABILITY_QOS;
    rqos.data_sharing().off();
    reader_ = subscriber_->create_datareader(in_topic_, rqos, listener);
    if (!writer_ || !reader_) throw std::runtime_error("Fast DDS: no writer or reader");
  }
  ~DdsEndpoint() {
    participant_->delete_contained_entities();
    factory_->delete_participant(participant_);
  }
  DdsEndpoint(const DdsEndpoint&) = delete;
  DdsEndpoint& operator=(const DdsEndpoint&) = delete;

  bool matched() const {
    dds::PublicationMatchedStatus pub;
    dds::SubscriptionMatchedStatus sub;
    writer_->get_publication_matched_status(pub);
    reader_->get_subscription_matched_status(sub);
    return pub.current_count > 0 && sub.current_count > 0;
  }
  dds::DataWriter* writer() { return writer_; }
  dds::DataReader* reader() { return reader_; }

 private:
  dds::DomainParticipantFactory* factory_ = nullptr;
  dds::DomainParticipant* participant_ = nullptr;
  dds::TypeSupport out_type_, in_type_;
  dds::Topic* out_topic_ = nullptr;
  dds::Topic* in_topic_ = nullptr;
  dds::Publisher* publisher_ = nullptr;
  dds::Subscriber* subscriber_ = nullptr;
  dds::DataWriter* writer_ = nullptr;
  dds::DataReader* reader_ = nullptr;
};

std::string ping_topic(std::size_t n) { return "slat_bench_ping_" + std::to_string(n); }
std::string pong_topic(std::size_t n) { return "slat_bench_pong_" + std::to_string(n); }

/// The DDS reader: answers from the listener, i.e. on the transport's receive thread.
class EchoListener : public dds::DataReaderListener {
 public:
  explicit EchoListener(std::uint32_t size) : sample_{std::vector<std::uint8_t>(size)} {
    ack_.bytes.resize(sizeof(Ack));
  }
  void set_writer(dds::DataWriter* w) { writer_ = w; }
  void on_data_available(dds::DataReader* reader) override {
    dds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const Nanoseconds now = monotonic_ns();
      std::uint64_t seq = 0;
      Nanoseconds stamp = 0;
      std::memcpy(&seq, sample_.bytes.data(), 8);
      std::memcpy(&stamp, sample_.bytes.data() + 8, 8);
      const Ack ack{seq, now - stamp};
      std::memcpy(ack_.bytes.data(), &ack, sizeof ack);
      if (auto* w = writer_.load()) w->write(&ack_);
    }
  }

 private:
  Blob sample_;
  Blob ack_;
  std::atomic<dds::DataWriter*> writer_{nullptr};
};

int peer_dds_echo(std::uint32_t size) {
  EchoListener listener(size);
  DdsEndpoint ep(size, pong_topic(size), sizeof(Ack), ping_topic(size), size, &listener);
  listener.set_writer(ep.writer());
  while (!g_stop) sleep_ns(10'000'000);
  return 0;
}

#ifdef SLAT_BENCH_ICEORYX
// -------------------------------------------------------------- iceoryx

int peer_iox_echo(std::uint32_t size) {
  slat::bench::iceoryx_init_runtime("slat-bench-echo-" + std::to_string(getpid()));
  auto ep = slat::bench::make_iceoryx_endpoint(g_partition, "pong" + std::to_string(size),
                                               "ping" + std::to_string(size));
  Payload<kSmall> head;  // only the sequence and the stamp: the reader uses the chunk in place
  while (!g_stop) {
    if (!ep->take(&head, 16, 100'000'000)) continue;
    const Nanoseconds now = monotonic_ns();
    const Ack ack{head.sequence, now - head.stamp_ns};
    ep->send(&ack, sizeof ack);
  }
  return 0;
}
#endif

int run_peer(int argc, char** argv) {
  struct sigaction sa {};
  sa.sa_handler = on_term;
  sigaction(SIGTERM, &sa, nullptr);  // no SA_RESTART: blocking calls return EINTR
  if (argc < 5) return 2;
  const std::string role = argv[2];
  const std::string arg = argv[3];  // namespace or fd
  const std::size_t size = std::stoul(argv[4]);
  const std::string extra = argc > 5 ? argv[5] : "";
  auto by_size = [&](auto fn) -> int {
    if (size == kSmall) return fn(std::integral_constant<std::size_t, kSmall>{});
    if (size == kMedium) return fn(std::integral_constant<std::size_t, kMedium>{});
    if (size == kImage) return fn(std::integral_constant<std::size_t, kImage>{});
    return 2;
  };
  if (role == "spin-read") return by_size([&](auto n) { return peer_spin_read<n()>(arg); });
  if (role == "write") return by_size([&](auto n) { return peer_write<n()>(arg, std::stoi(extra)); });
  if (role == "board-echo")
    return by_size([&](auto n) { return peer_board_echo<n()>(arg, extra == "view"); });
  if (role == "uds-echo") return by_size([&](auto n) { return peer_uds_echo<n()>(std::stoi(arg)); });
  if (role == "dds-echo") {
    g_domain = std::stoi(arg);
    g_partition = extra;
    return peer_dds_echo(static_cast<std::uint32_t>(size));
  }
#ifdef SLAT_BENCH_ICEORYX
  if (role == "iox-echo") {
    g_partition = extra;
    return peer_iox_echo(static_cast<std::uint32_t>(size));
  }
#endif
  return 2;
}

// ------------------------------------------------------ op benchmarks

constexpr std::int64_t kOpsSmall = 200'000;
constexpr std::int64_t kOpsImage = 2'000;

/// Write cost; `readers` processes spin-read the same entry meanwhile.
template <std::size_t N>
void BM_Write(benchmark::State& state) {
  const bool busy_reader = state.range(0) != 0;
  const auto name = board(g_ns, "load" + std::to_string(N));
  std::vector<Nanoseconds> samples;
  samples.reserve(static_cast<std::size_t>(state.max_iterations));
  {
    shm::BoardWriter writer(name, load_layout<N>());
    auto value = make_payload<N>();
    PeerGuard peer;
    if (busy_reader) {
      peer.pid = spawn_peer({"spin-read", g_ns, std::to_string(N)});
      sleep_ns(200'000'000);
    }
    std::uint64_t seq = 0;
    if constexpr (kIsRing<N>) {
      auto out = writer.template ring<Payload<N>>("value");
      for (auto _ : state) {
        value->sequence = ++seq;
        const Nanoseconds t0 = monotonic_ns();
        value->stamp_ns = t0;
        std::memcpy(&out.begin(), value.get(), N);
        out.commit(t0);
        const Nanoseconds t1 = monotonic_ns();
        samples.push_back(t1 - t0);
        state.SetIterationTime(static_cast<double>(t1 - t0) * 1e-9);
      }
    } else {
      auto out = writer.template latest<Payload<N>>("value");
      for (auto _ : state) {
        value->sequence = ++seq;
        const Nanoseconds t0 = monotonic_ns();
        out.write(*value, t0);
        const Nanoseconds t1 = monotonic_ns();
        samples.push_back(t1 - t0);
        state.SetIterationTime(static_cast<double>(t1 - t0) * 1e-9);
      }
    }
  }
  shm::remove_board(name);
  report(state, samples,
         "op:write " + std::string(kIsRing<N> ? "ring copy-in" : "latest") + ":" + std::to_string(N) +
             ":" + (busy_reader ? "reader spinning" : "no reader"),
         N);
}

enum class ReadKind { copy, view, raw };

/// Read cost; another process writes the entry once (0), at 1 kHz (1) or in a tight loop (2).
template <std::size_t N, ReadKind kind>
void BM_Read(benchmark::State& state) {
  static const int kRates[] = {0, 1000, -1};
  const int rate = kRates[state.range(0)];
  const auto name = board(g_ns, "load" + std::to_string(N));
  std::vector<Nanoseconds> samples;
  samples.reserve(static_cast<std::size_t>(state.max_iterations));
  std::int64_t misses = 0;
  {
    PeerGuard peer;
    peer.pid = spawn_peer({"write", g_ns, std::to_string(N), std::to_string(rate)});
    auto reader = shm::BoardReader::wait_open(name, load_layout<N>(), 5 * slat::core::kNanosPerSecond);
    if (!reader) {
      state.SkipWithError("the writer process did not create its board");
      return;
    }
    auto out = make_payload<N>();
    std::uint64_t sum = 0;
    if constexpr (kIsRing<N>) {
      auto in = reader->template ring<Payload<N>>("value");
      while (in.version() == 0) sleep_ns(1'000'000);
      auto raw = reader->raw_slots("value");
      for (auto _ : state) {
        const Nanoseconds t0 = monotonic_ns();
        if constexpr (kind == ReadKind::view) {
          auto v = in.latest();
          if (v && v->valid()) sum += v->info().version; else ++misses;
        } else if constexpr (kind == ReadKind::copy) {
          if (auto s = in.copy_latest(*out)) sum += s->version; else ++misses;
        } else {
          if (auto s = raw.read(std::span(reinterpret_cast<std::byte*>(out.get()), N))) sum += s->version; else ++misses;
        }
        const Nanoseconds t1 = monotonic_ns();
        samples.push_back(t1 - t0);
        state.SetIterationTime(static_cast<double>(t1 - t0) * 1e-9);
      }
    } else {
      auto in = reader->template latest<Payload<N>>("value");
      while (in.version() == 0) sleep_ns(1'000'000);
      auto raw = reader->raw_slots("value");
      for (auto _ : state) {
        const Nanoseconds t0 = monotonic_ns();
        if constexpr (kind == ReadKind::raw) {
          if (auto s = raw.read(std::span(reinterpret_cast<std::byte*>(out.get()), N))) sum += s->version; else ++misses;
        } else {
          if (auto s = in.read()) sum += s->value.sequence; else ++misses;
        }
        const Nanoseconds t1 = monotonic_ns();
        samples.push_back(t1 - t0);
        state.SetIterationTime(static_cast<double>(t1 - t0) * 1e-9);
      }
    }
    benchmark::DoNotOptimize(sum);
  }
  shm::remove_board(name);
  state.counters["misses"] = static_cast<double>(misses);
  static const char* kWriters[] = {"writer idle", "writer 1 kHz", "writer spinning"};
  const char* what = kind == ReadKind::raw    ? "raw EntrySlots.read"
                     : kind == ReadKind::view ? "ring view"
                     : kIsRing<N>             ? "ring copy_latest"
                                              : "latest read()";
  report(state, samples,
         "op:read " + std::string(what) + ":" + std::to_string(N) + ":" + kWriters[state.range(0)], N);
}

/// The floor of every per-op number: two reads of the clock.
void BM_ClockOverhead(benchmark::State& state) {
  std::vector<Nanoseconds> samples;
  samples.reserve(static_cast<std::size_t>(state.max_iterations));
  for (auto _ : state) {
    const Nanoseconds t0 = monotonic_ns();
    const Nanoseconds t1 = monotonic_ns();
    samples.push_back(t1 - t0);
    state.SetIterationTime(static_cast<double>(t1 - t0) * 1e-9);
  }
  report(state, samples, "", 0);
}

// ------------------------------------------------- wake-up benchmarks

constexpr std::int64_t kWakeSmall = 5'000;
constexpr std::int64_t kWakeImage = 2'000;
constexpr int kWarmup = 50;

/// Runs the ping loop: send(seq) publishes a stamped message, ack(seq) waits
/// for the peer's answer and returns the latency it measured (< 0: timeout).
template <class Send, class AwaitAck>
void wake_loop(benchmark::State& state, const std::string& key, std::size_t bytes, Send send,
               AwaitAck await_ack) {
  std::vector<Nanoseconds> samples;
  samples.reserve(static_cast<std::size_t>(state.max_iterations));
  std::uint64_t seq = 0;
  int warm = 0;
  for (int tries = 0; warm < kWarmup && tries < 50 * kWarmup; ++tries) {
    sleep_ns(kGapNs);
    send(++seq);
    if (await_ack(seq, tries < kWarmup ? 200'000'000 : kAckTimeoutNs) >= 0) ++warm;
  }
  if (warm < kWarmup) {
    state.SkipWithError("the peer does not answer");
    return;
  }
  std::int64_t lost = 0;
  for (auto _ : state) {
    sleep_ns(kGapNs);
    send(++seq);
    const Nanoseconds latency = await_ack(seq, kAckTimeoutNs);
    if (latency < 0) {
      ++lost;
      state.SetIterationTime(0);
      continue;
    }
    samples.push_back(latency);
    state.SetIterationTime(static_cast<double>(latency) * 1e-9);
  }
  state.counters["lost"] = static_cast<double>(lost);
  report(state, samples, key, bytes);
}

template <std::size_t N>
void BM_WakeBoard(benchmark::State& state) {
  // 0: the reader copies the value; 1: it uses the slot in place (view);
  // 2: view, and the writer produced the image in the slot before the stamp
  // (what a camera driver or renderer writing into the board does).
  const bool view = state.range(0) != 0;
  const bool in_place = state.range(0) == 2;
  const auto ping = board(g_ns, "ping" + std::to_string(N));
  const auto pong = board(g_ns, "pong" + std::to_string(N));
  {
    shm::BoardWriter writer(ping, ping_layout<N>());
    PeerGuard peer;
    peer.pid = spawn_peer({"board-echo", g_ns, std::to_string(N), view ? "view" : "copy"});
    auto acks = shm::BoardReader::wait_open(pong, pong_layout(N), 5 * slat::core::kNanosPerSecond);
    if (!acks) {
      state.SkipWithError("the reader process did not create its board");
      return;
    }
    auto ack_in = acks->latest<Ack>("ack");
    auto value = make_payload<N>();
    std::uint64_t ack_seen = 0;
    auto await_ack = [&](std::uint64_t seq, Nanoseconds timeout) -> Nanoseconds {
      const Nanoseconds deadline = monotonic_ns() + timeout;
      while (true) {
        const Nanoseconds left = deadline - monotonic_ns();
        if (left <= 0 || !ack_in.wait_newer(ack_seen, left)) return -1;
        auto a = ack_in.read();
        if (!a) continue;
        ack_seen = a->info.version;
        if (a->value.sequence == seq) return a->value.latency_ns;
      }
    };
    std::string key;
    if constexpr (kIsRing<N>) {
      key = std::string(in_place ? "board_inplace" : view ? "board" : "board_copy") + "/" +
            std::to_string(N);
      auto out = writer.template ring<Payload<N>>("value");
      wake_loop(state, key, N, [&](std::uint64_t seq) {
        value->sequence = seq;
        if (in_place) {
          auto& slot = out.begin();
          std::memcpy(&slot, value.get(), N);  // "rendered" before the clock starts
          slot.stamp_ns = monotonic_ns();
          out.commit(slot.stamp_ns);
        } else {
          value->stamp_ns = monotonic_ns();
          std::memcpy(&out.begin(), value.get(), N);  // the image goes into the board
          out.commit(value->stamp_ns);
        }
      }, await_ack);
    } else {
      key = "board/" + std::to_string(N);
      auto out = writer.template latest<Payload<N>>("value");
      wake_loop(state, key, N, [&](std::uint64_t seq) {
        value->sequence = seq;
        value->stamp_ns = monotonic_ns();
        out.write(*value, value->stamp_ns);
      }, await_ack);
    }
  }
  shm::remove_board(ping);
  shm::remove_board(pong);
}

template <std::size_t N>
void BM_WakeUds(benchmark::State& state) {
  int fds[2];
  if (socketpair(AF_UNIX, SOCK_STREAM, 0, fds) != 0) {
    state.SkipWithError("socketpair failed");
    return;
  }
  fcntl(fds[0], F_SETFD, FD_CLOEXEC);
  PeerGuard peer;
  peer.pid = spawn_peer({"uds-echo", std::to_string(fds[1]), std::to_string(N)});
  close(fds[1]);
  const int fd = fds[0];
  auto value = make_payload<N>();
  auto await_ack = [&](std::uint64_t seq, Nanoseconds) -> Nanoseconds {
    Ack ack;
    do {
      if (!recv_all(fd, &ack, sizeof ack)) return -1;
    } while (ack.sequence != seq);
    return ack.latency_ns;
  };
  wake_loop(state, "uds/" + std::to_string(N), N, [&](std::uint64_t seq) {
    value->sequence = seq;
    value->stamp_ns = monotonic_ns();
    send_all(fd, value.get(), N);
  }, await_ack);
  close(fd);
}

template <std::size_t N>
void BM_WakeDds(benchmark::State& state) {
  PeerGuard peer;
  peer.pid = spawn_peer({"dds-echo", std::to_string(g_domain), std::to_string(N), g_partition});
  DdsEndpoint ep(N, ping_topic(N), N, pong_topic(N), sizeof(Ack));
  const Nanoseconds deadline = monotonic_ns() + 10 * slat::core::kNanosPerSecond;
  while (!ep.matched() && monotonic_ns() < deadline) sleep_ns(1'000'000);
  if (!ep.matched()) {
    state.SkipWithError("Fast DDS: the peer was not discovered");
    return;
  }
  Blob out{std::vector<std::uint8_t>(N)};
  Blob in{std::vector<std::uint8_t>(sizeof(Ack))};
  auto await_ack = [&](std::uint64_t seq, Nanoseconds timeout) -> Nanoseconds {
    const Nanoseconds deadline_ack = monotonic_ns() + timeout;
    while (true) {
      const Nanoseconds left = deadline_ack - monotonic_ns();
      if (left <= 0) return -1;
      if (!ep.reader()->wait_for_unread_message(
              eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(left / 1'000'000'000),
                                             static_cast<std::uint32_t>(left % 1'000'000'000))))
        return -1;
      dds::SampleInfo info;
      while (ep.reader()->take_next_sample(&in, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        Ack ack;
        std::memcpy(&ack, in.bytes.data(), sizeof ack);
        if (ack.sequence == seq) return ack.latency_ns;
      }
    }
  };
  wake_loop(state, "fastdds/" + std::to_string(N), N, [&](std::uint64_t seq) {
    const Nanoseconds stamp = monotonic_ns();
    std::memcpy(out.bytes.data(), &seq, 8);
    std::memcpy(out.bytes.data() + 8, &stamp, 8);
    ep.writer()->write(&out);
  }, await_ack);
}

#ifdef SLAT_BENCH_ICEORYX
pid_t g_roudi = -1;

/// Starts a RouDi (iceoryx's broker) for this run unless one runs already,
/// then registers this process with it.
bool start_iceoryx() {
  if (access("/dev/shm/iceoryx_mgmt", F_OK) != 0) {
    const pid_t pid = fork();
    if (pid < 0) return false;
    if (pid == 0) {
      const int devnull = open("/dev/null", O_WRONLY);
      if (devnull >= 0) {
        dup2(devnull, 1);
        dup2(devnull, 2);
      }
      execlp("iox-roudi", "iox-roudi", static_cast<char*>(nullptr));
      _exit(127);
    }
    g_roudi = pid;
    g_peers.insert(pid);
    for (int i = 0; i < 50 && access("/dev/shm/iceoryx_mgmt", F_OK) != 0; ++i) sleep_ns(100'000'000);
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) {
      g_peers.erase(pid);
      std::fprintf(stderr, "iceoryx: iox-roudi exited (status %d)\n", status);
      return false;
    }
    sleep_ns(300'000'000);
  }
  slat::bench::iceoryx_init_runtime("slat-bench-" + std::to_string(getpid()));
  return true;
}

template <std::size_t N>
void BM_WakeIox(benchmark::State& state) {
  static const bool ready = start_iceoryx();  // only when an iceoryx benchmark runs
  if (!ready) {
    state.SkipWithError("iceoryx: no RouDi");
    return;
  }
  PeerGuard peer;
  peer.pid = spawn_peer({"iox-echo", "-", std::to_string(N), g_partition});
  auto ep = slat::bench::make_iceoryx_endpoint(g_partition, "ping" + std::to_string(N),
                                               "pong" + std::to_string(N));
  auto value = make_payload<N>();
  auto await_ack = [&](std::uint64_t seq, Nanoseconds timeout) -> Nanoseconds {
    const Nanoseconds deadline = monotonic_ns() + timeout;
    Ack ack;
    while (true) {
      const Nanoseconds left = deadline - monotonic_ns();
      if (left <= 0) return -1;
      if (ep->take(&ack, sizeof ack, left) && ack.sequence == seq) return ack.latency_ns;
    }
  };
  // The payload is copied into the loaned chunk, as the image into the board's slot.
  wake_loop(state, "iceoryx/" + std::to_string(N), N, [&](std::uint64_t seq) {
    value->sequence = seq;
    value->stamp_ns = monotonic_ns();
    ep->send(value.get(), N);
  }, await_ack);
}
#endif

// ----------------------------------------------------------- summary

void print_summary() {
  auto& r = results();
  if (r.empty()) return;
  bool header = false;
  for (const std::size_t n : {kSmall, kMedium, kImage}) {
    for (const auto& [key, runs] : r) {
      if (key.rfind("op:", 0) != 0) continue;
      const auto a = key.find(':', 3);
      const auto b = key.find(':', a + 1);
      if (key.substr(a + 1, b - a - 1) != std::to_string(n)) continue;
      if (!header) {
        std::printf("\nBlackboard operations, median over runs of each run's percentile (ns)\n");
        std::printf("%-10s %-32s %-18s %10s %10s\n", "payload", "operation", "other process",
                    "p50", "p99");
        header = true;
      }
      std::printf("%-10zu %-32s %-18s %10.0f %10.0f\n", n, key.substr(3, a - 3).c_str(),
                  key.substr(b + 1).c_str(), median_of(runs, &Percentiles::p50),
                  median_of(runs, &Percentiles::p99));
    }
  }
  std::printf("\nWake-up latency, one way, median over runs of each run's percentile (us)\n");
  std::printf("%-10s %-14s %14s %14s %16s %16s\n", "payload", "transport", "p50", "p99",
              "p50 / board", "p99 / board");
  for (const std::size_t n : {kSmall, kMedium, kImage}) {
    const auto b = r.find("board/" + std::to_string(n));
    for (const char* t : {"board", "board_copy", "board_inplace", "uds", "fastdds", "iceoryx"}) {
      const auto it = r.find(std::string(t) + "/" + std::to_string(n));
      if (it == r.end()) continue;
      const double p50 = median_of(it->second, &Percentiles::p50);
      const double p99 = median_of(it->second, &Percentiles::p99);
      double x50 = 0, x99 = 0;
      if (b != r.end()) {
        x50 = p50 / median_of(b->second, &Percentiles::p50);
        x99 = p99 / median_of(b->second, &Percentiles::p99);
      }
      std::printf("%-10zu %-14s %14.1f %14.1f %15.1fx %15.1fx\n", n, t, p50 / 1e3, p99 / 1e3, x50,
                  x99);
    }
  }
  std::fflush(stdout);
}

void cleanup() {
  for (const pid_t pid : std::set<pid_t>(g_peers)) stop_peer(pid);
  if (!g_ns.empty()) remove_boards_of(g_ns);
}

template <std::size_t N>
void register_size() {
  const std::string n = std::to_string(N);
  const std::int64_t ops = kIsRing<N> ? kOpsImage : kOpsSmall;
  const std::int64_t wakes = kIsRing<N> ? kWakeImage : kWakeSmall;
  const char* entry = kIsRing<N> ? "ring" : "latest";
  benchmark::RegisterBenchmark(("op/board_write/" + n + "/" + entry).c_str(), BM_Write<N>)
      ->ArgName("busy_reader")->Arg(0)->Arg(1)->UseManualTime()->Iterations(ops);
  if constexpr (kIsRing<N>) {
    benchmark::RegisterBenchmark(("op/board_read_view/" + n).c_str(), BM_Read<N, ReadKind::view>)
        ->ArgName("writer")->Arg(0)->Arg(1)->Arg(2)->UseManualTime()->Iterations(kOpsSmall);
    benchmark::RegisterBenchmark(("op/board_read_copy/" + n).c_str(), BM_Read<N, ReadKind::copy>)
        ->ArgName("writer")->Arg(0)->Arg(1)->Arg(2)->UseManualTime()->Iterations(ops);
    benchmark::RegisterBenchmark(("op/board_read_raw/" + n).c_str(), BM_Read<N, ReadKind::raw>)
        ->ArgName("writer")->Arg(0)->UseManualTime()->Iterations(ops);
  } else {
    benchmark::RegisterBenchmark(("op/board_read/" + n).c_str(), BM_Read<N, ReadKind::copy>)
        ->ArgName("writer")->Arg(0)->Arg(1)->Arg(2)->UseManualTime()->Iterations(ops);
    benchmark::RegisterBenchmark(("op/board_read_raw/" + n).c_str(), BM_Read<N, ReadKind::raw>)
        ->ArgName("writer")->Arg(0)->UseManualTime()->Iterations(ops);
  }
  if constexpr (kIsRing<N>) {
    benchmark::RegisterBenchmark(("wakeup/board/" + n + "/view").c_str(), BM_WakeBoard<N>)
        ->Arg(1)->UseManualTime()->Iterations(wakes);
    benchmark::RegisterBenchmark(("wakeup/board/" + n + "/copy").c_str(), BM_WakeBoard<N>)
        ->Arg(0)->UseManualTime()->Iterations(wakes);
    benchmark::RegisterBenchmark(("wakeup/board/" + n + "/view_in_place").c_str(), BM_WakeBoard<N>)
        ->Arg(2)->UseManualTime()->Iterations(wakes);
  } else {
    benchmark::RegisterBenchmark(("wakeup/board/" + n).c_str(), BM_WakeBoard<N>)
        ->Arg(0)->UseManualTime()->Iterations(wakes);
  }
  benchmark::RegisterBenchmark(("wakeup/uds/" + n).c_str(), BM_WakeUds<N>)
      ->UseManualTime()->Iterations(wakes);
  benchmark::RegisterBenchmark(("wakeup/fastdds_shm/" + n).c_str(), BM_WakeDds<N>)
      ->UseManualTime()->Iterations(wakes);
#ifdef SLAT_BENCH_ICEORYX
  benchmark::RegisterBenchmark(("wakeup/iceoryx/" + n).c_str(), BM_WakeIox<N>)
      ->UseManualTime()->Iterations(wakes);
#endif
}

}  // namespace

int main(int argc, char** argv) {
  char self[4096];
  const ssize_t len = readlink("/proc/self/exe", self, sizeof self - 1);
  if (len <= 0) return 1;
  self[len] = '\0';
  g_self = self;
  if (argc > 1 && std::string_view(argv[1]) == "--peer") return run_peer(argc, argv);

  g_ns = "bench" + std::to_string(getpid());
  g_domain = 100 + static_cast<int>(getpid() % 100);
  g_partition = g_ns;
  prctl(PR_SET_TIMERSLACK, 1UL);  // the gaps between wake-ups are short sleeps
  std::atexit(cleanup);

  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RegisterBenchmark("op/clock_overhead", BM_ClockOverhead)
      ->UseManualTime()->Iterations(kOpsSmall);
  register_size<kSmall>();
  register_size<kMedium>();
  register_size<kImage>();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  print_summary();
  cleanup();
  return 0;
}
