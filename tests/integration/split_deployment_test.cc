// The split deployment for real: the edge (map service, goal gateway) and the car (sim,
// perception, localization, planner, pilot) run as `altpilot up` and `altpilot drive` with the
// configs of deploy/car-edge/ in two network namespaces joined by a veth pair, over mutual TLS.
// A mission drives across the split; the link is cut mid-mission (the car must keep driving on
// its cached map and landmarks); an operator adds a landmark on the edge during the cut; the
// link comes back and the landmark must reach the car's localization. Bytes per tick and per-RPC
// latency across the link are measured and written to tests/artifacts/split_deployment.json.
//
// A sibling runs a shorter mission over a slow, lossy, narrow link (tc, nftables).
//
// The REST API on the edge is HTTPS (rest.tls). Needs root and `ip netns` (iproute2). Where
// namespaces cannot be made the test says why and is skipped, never passed.
#include <fcntl.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>
#include <thread>
#include <tuple>

#include <grpcpp/create_channel.h>
#include <grpcpp/security/credentials.h>
#include <gtest/gtest.h>

#include "absl/strings/str_cat.h"
#include "absl/synchronization/mutex.h"
#include "altpilot/v1/map.grpc.pb.h"
#include "altpilot/v1/pilot.grpc.pb.h"
#include "common/config.h"
#include "common/rpc/client.h"
#include "common/rpc/tls.h"
#include "httplib.h"
#include "nlohmann/json.hpp"
#include "tests/integration/child_process.h"
#include "tests/integration/delay_relay.h"

namespace altpilot {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;
using Clock = std::chrono::steady_clock;

constexpr char kEdgeAddress[] = "10.200.0.1";
constexpr char kCarAddress[] = "10.200.0.2";
constexpr char kOperatorToken[] = "split-test-operator-token-0123456789";

int Shell(const std::string& command) { return std::system((command + " > /dev/null 2>&1").c_str()); }

// iproute2's `ip` (ChildProcess execs a path, not a name).
std::string IpPath() {
  for (const char* p : {"/usr/sbin/ip", "/sbin/ip", "/usr/bin/ip", "/bin/ip"}) {
    if (access(p, X_OK) == 0) return p;
  }
  return "";
}

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5))];
}

// Two network namespaces and a veth pair between them, removed again at destruction.
class SplitNetwork {
 public:
  SplitNetwork() {
    const std::string id = std::to_string(getpid());
    edge_ = "altpilot-edge-" + id;
    car_ = "altpilot-car-" + id;
    edge_if_ = "ape" + id.substr(0, 10);
    car_if_ = "apc" + id.substr(0, 10);
  }
  ~SplitNetwork() {
    (void)Shell("ip netns del " + edge_);
    (void)Shell("ip netns del " + car_);
  }
  // Empty on success, else what failed.
  std::string Create() {
    if (geteuid() != 0) return "needs root to create network namespaces";
    if (IpPath().empty()) return "needs iproute2's `ip`";
    if (Shell("ip netns add " + edge_) != 0) return "`ip netns add` failed (no network namespaces in this environment?)";
    const std::vector<std::string> steps = {
        "ip netns add " + car_,
        "ip link add " + edge_if_ + " type veth peer name " + car_if_,
        "ip link set " + edge_if_ + " netns " + edge_,
        "ip link set " + car_if_ + " netns " + car_,
        "ip -n " + edge_ + " addr add " + kEdgeAddress + "/24 dev " + edge_if_,
        "ip -n " + car_ + " addr add " + kCarAddress + "/24 dev " + car_if_,
        "ip -n " + edge_ + " link set lo up",
        "ip -n " + car_ + " link set lo up",
        "ip -n " + edge_ + " link set " + edge_if_ + " up",
        "ip -n " + car_ + " link set " + car_if_ + " up",
    };
    for (const std::string& step : steps) {
      if (Shell(step) != 0) return "`" + step + "` failed";
    }
    return "";
  }
  // The calling thread (and the threads it starts afterwards) joins `ns`.
  static bool Enter(const std::string& ns) {
    const int fd = open(("/var/run/netns/" + ns).c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return false;
    const bool ok = setns(fd, CLONE_NEWNET) == 0;
    close(fd);
    return ok;
  }
  bool SetCarLink(bool up) { return Shell("ip -n " + car_ + " link set " + car_if_ + (up ? " up" : " down")) == 0; }
  // Bytes through the car's end of the link, both directions.
  uint64_t CarLinkBytes() const {
    uint64_t total = 0;
    for (const char* dir : {"rx_bytes", "tx_bytes"}) {
      FILE* p = popen(("ip netns exec " + car_ + " cat /sys/class/net/" + car_if_ + "/statistics/" + dir).c_str(), "r");
      if (p == nullptr) return 0;
      unsigned long long v = 0;
      if (fscanf(p, "%llu", &v) == 1) total += v;
      pclose(p);
    }
    return total;
  }
  // Degrades the link in both directions: `loss_pct` of the packets dropped at random and at
  // most `rate_kbit`, on each end's egress, and `delay_ms` ± `jitter_ms` each way. With sch_netem
  // (this kernel may not have it) all of it is netem's; else the loss is nftables', the rate tc's
  // token bucket, and the delay a DelayRelay that the car's nftables redirects each connection
  // across the link through (the car's to the edge's map service, the edge's to the car's pilot).
  // Call it from a thread in the car's namespace before the connections are made. Returns what
  // was applied, or empty with `*why` on failure.
  std::string Degrade(int delay_ms, int jitter_ms, int loss_pct, int rate_kbit, std::string* why) {
    std::string applied;
    for (const auto& [ns, dev] : {std::pair{edge_, edge_if_}, std::pair{car_, car_if_}}) {
      const std::string in = "ip netns exec " + ns + " ";
      const std::string netem = absl::StrCat(in, "tc qdisc add dev ", dev, " root netem delay ", delay_ms / 2, "ms ",
                                             jitter_ms / 2, "ms loss ", loss_pct, "% rate ", rate_kbit, "kbit");
      if (Shell(netem) == 0) {
        applied = absl::StrCat("netem: delay ", delay_ms, " ms ± ", jitter_ms,
                               " ms each way (half on each end), loss ", loss_pct, " %, rate ", rate_kbit, " kbit/s");
        continue;
      }
      const std::vector<std::string> steps = {
          absl::StrCat(in, "tc qdisc add dev ", dev, " root tbf rate ", rate_kbit, "kbit burst 32kbit latency 400ms"),
          in + "nft add table inet altpilot_faults",
          in + "nft add chain inet altpilot_faults out '{ type filter hook output priority 0; }'",
          absl::StrCat(in, "nft add rule inet altpilot_faults out oifname ", dev, " numgen random mod 100 '<' ",
                       loss_pct, " drop"),
      };
      for (const std::string& step : steps) {
        if (Shell(step) != 0) {
          *why = "`" + step + "` failed";
          return "";
        }
      }
      applied.clear();
    }
    if (!applied.empty()) return applied;
    constexpr int kMark = 0x2a;  // the relays' own connections, which the redirect lets through
    const std::string in = "ip netns exec " + car_ + " ";
    const std::vector<std::string> steps = {
        in + "nft add table ip altpilot_delay",
        in + "nft add chain ip altpilot_delay out '{ type nat hook output priority -100; }'",
        absl::StrCat(in, "nft add rule ip altpilot_delay out meta mark != ", kMark, " ip daddr ", kEdgeAddress,
                     " tcp dport 50051 redirect to :15051"),
        in + "nft add chain ip altpilot_delay pre '{ type nat hook prerouting priority -100; }'",
        absl::StrCat(in, "nft add rule ip altpilot_delay pre ip daddr ", kCarAddress,
                     " tcp dport 50057 redirect to :15057"),
    };
    for (const std::string& step : steps) {
      if (Shell(step) != 0) {
        *why = "`" + step + "` failed";
        return "";
      }
    }
    for (const auto& [listen, host, port] :
         {std::tuple{15051, kEdgeAddress, 50051}, std::tuple{15057, kCarAddress, 50057}}) {
      testing::DelayRelay::Options o;
      o.listen_port = static_cast<uint16_t>(listen);
      o.upstream_host = host;
      o.upstream_port = static_cast<uint16_t>(port);
      o.delay_ms = delay_ms;
      o.jitter_ms = jitter_ms;
      o.mark = kMark;
      auto relay = testing::DelayRelay::Start(o, why);
      if (!relay) return "";
      relays_.push_back(std::move(relay));
    }
    return absl::StrCat("loss ", loss_pct, " % (nftables) and at most ", rate_kbit,
                        " kbit/s (tc tbf) on both ends; delay ", delay_ms, " ms ± ", jitter_ms,
                        " ms each way in a relay (this kernel has no sch_netem)");
  }
  uint64_t RelayedConnections() const {
    uint64_t n = 0;
    for (const auto& r : relays_) n += r->connections();
    return n;
  }
  const std::string& edge() const { return edge_; }
  const std::string& car() const { return car_; }

 private:
  std::string edge_, car_, edge_if_, car_if_;
  std::vector<std::unique_ptr<testing::DelayRelay>> relays_;
};

// What the test watches of the mission, from the pilot's Watch stream (read on its own thread).
struct Observed {
  absl::Mutex mu;
  v1::MissionStatus latest ABSL_GUARDED_BY(mu);
  uint64_t statuses ABSL_GUARDED_BY(mu) = 0;
  bool ended ABSL_GUARDED_BY(mu) = false;
  std::string end ABSL_GUARDED_BY(mu);  // how the stream ended
  v1::MissionStatus Latest() {
    absl::MutexLock l(&mu);
    return latest;
  }
};

class SplitDeploymentTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = (std::filesystem::temp_directory_path() / absl::StrCat("altpilot-split-", getpid())).string();
    std::filesystem::create_directories(dir_ + "/work");
    std::filesystem::create_directories(dir_ + "/edge");
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }

  // This run's certificates, operator token and town (of `size_m`).
  void Prepare(int size_m) {
    certs_ = dir_ + "/certs";
    ASSERT_EQ(Shell(source_ + "/scripts/make-test-certs.sh " + certs_), 0);
    std::ofstream(dir_ + "/tokens.yaml") << "tokens:\n  - {token: " << kOperatorToken
                                         << ", role: operator, name: split-test}\n";
    town_ = dir_ + "/town.osm";
    ASSERT_EQ(Shell(absl::StrCat(bin_, " town --out ", town_, " --seed 3 --size ", size_m)), 0);
  }
  std::vector<std::string> Tls(const std::string& node) const {
    return {"--set", "tls.ca=" + certs_ + "/ca.pem", "--set", "tls.cert=" + certs_ + "/" + node + ".pem",
            "--set", "tls.key=" + certs_ + "/" + node + ".key"};
  }
  // The edge: the deploy config as shipped, with this run's files.
  std::vector<std::string> EdgeArgv(const SplitNetwork& net) const {
    std::vector<std::string> argv = {IpPath(),   "netns", "exec", net.edge(), bin_, "up", "--config",
                                     source_ + "/deploy/car-edge/edge.yaml",
                                     "--set", "map.landmarks.store=" + dir_ + "/edge/landmarks.db",
                                     "--set", "goal_gateway.goals.store=" + dir_ + "/edge/goals.db",
                                     "--set", "goal_gateway.auth.tokens_file=" + dir_ + "/tokens.yaml",
                                     // The car's simulator writes the given map here (one filesystem).
                                     "--set", "map.map.load_dirs=[" + dir_ + "/work]"};
    for (const std::string& a : Tls("edge")) argv.push_back(a);
    for (const std::string& a :
         {"goal_gateway.rest.tls.cert=" + certs_ + "/edge.pem", "goal_gateway.rest.tls.key=" + certs_ + "/edge.key"}) {
      argv.push_back("--set");
      argv.push_back(a);
    }
    return argv;
  }
  // The car: its services and one mission of at least `min_route_m`, the map and landmarks from
  // the edge.
  std::vector<std::string> CarArgv(const SplitNetwork& net, int min_route_m) const {
    const std::string given = dir_ + "/work/given.osm";
    std::vector<std::string> argv = {IpPath(), "netns", "exec", net.car(), bin_, "drive", "--config",
                                     source_ + "/deploy/car-edge/car.yaml",
                                     "--set", "localization.map_path=" + given,
                                     "--set", "planner.map_path=" + given,
                                     "--set", "localization.landmarks_cache=" + dir_ + "/work/landmarks-cache.json",
                                     "--map", town_, "--goal-xy", "0,0", "--min-route", std::to_string(min_route_m),
                                     "--seed", "1", "--work-dir", dir_ + "/work", "--oracle-world",
                                     // The detection thresholds of near-oracle features.
                                     "--set", "localization.observation.agreement_min_similarity=0.7",
                                     "--set", "localization.observation.miss_penalty=0.1"};
    for (const std::string& a : Tls("car")) argv.push_back(a);
    return argv;
  }
  // The test as a client on the car, over the same mutual TLS.
  void ConnectAsCar() {
    auto tls_config = Config::FromYaml(absl::StrCat("tls: {ca: ", certs_, "/ca.pem, cert: ", certs_,
                                                    "/car.pem, key: ", certs_, "/car.key}"));
    ASSERT_TRUE(tls_config.ok()) << tls_config.status();
    auto car_tls = rpc::TlsConfigFrom(*tls_config);
    ASSERT_TRUE(car_tls.ok()) << car_tls.status();
    rpc::SetProcessTls(*car_tls);
  }
  // An operator on the edge adds a landmark (REST over HTTPS, as the dashboard does): its revision,
  // or 0 with `*why`. httplib makes its socket on the calling thread: a thread in the edge's namespace.
  uint64_t AddLandmarkOnTheEdge(const SplitNetwork& net, const std::string& tag, std::string* why) const {
    int status = 0;
    std::string body;
    std::thread desk([&] {
      if (!SplitNetwork::Enter(net.edge())) return;
      httplib::SSLClient cli(kEdgeAddress, 8080);
      cli.set_ca_cert_path((certs_ + "/ca.pem").c_str());
      cli.enable_server_certificate_verification(true);
      cli.set_connection_timeout(5);
      cli.set_read_timeout(10);
      httplib::Headers headers = {{"Authorization", std::string("Bearer ") + kOperatorToken}};
      auto res = cli.Post("/v1/landmarks", headers,
                          R"({"positionMap": {"x": 5, "y": 5}, "tag": ")" + tag + R"("})", "application/json");
      if (!res) return;
      status = res->status;
      body = res->body;
    });
    desk.join();
    const auto added = nlohmann::json::parse(body, nullptr, false);
    if (status != 200 || !added.is_object() || !added.contains("revision")) {
      *why = absl::StrCat("HTTP ", status, ": ", body);
      return 0;
    }
    return std::stoull(added["revision"].get<std::string>());
  }

  std::string dir_, certs_, town_;
  const std::string bin_ = testing::BinDir() + "/altpilot";
  const std::string source_ = ALTPILOT_SOURCE_DIR;
};

// Waits until `pred(status)` holds for the latest status, the mission ends, or `timeout` passes.
template <typename Pred>
bool WaitFor(Observed& seen, Pred pred, std::chrono::milliseconds timeout) {
  const auto until = Clock::now() + timeout;
  while (Clock::now() < until) {
    {
      absl::MutexLock l(&seen.mu);
      if (pred(seen.latest)) return true;
      if (seen.ended) return false;
    }
    std::this_thread::sleep_for(milliseconds(50));
  }
  return false;
}

// A run's numbers: build/tests/artifacts/NAME.json, and one line on stdout.
void Report(const std::string& name, const std::string& label, const nlohmann::json& numbers) {
  const std::string artifacts = std::string(ALTPILOT_BINARY_DIR) + "/tests/artifacts";
  std::filesystem::create_directories(artifacts);
  std::ofstream(artifacts + "/" + name + ".json") << numbers.dump(2) << "\n";
  std::cout << label << ": " << numbers.dump() << std::endl;
}

// The pilot's Watch stream read into `seen` on a thread of its own, until the mission ends or the
// watch is destroyed.
class PilotWatch {
 public:
  PilotWatch(const std::string& pilot_address, Observed* seen)
      : stub_(v1::PilotService::NewStub(rpc::MakeChannel(pilot_address))) {
    ctx_.set_deadline(std::chrono::system_clock::now() + std::chrono::minutes(10));
    thread_ = std::thread([this, seen] {
      auto reader = stub_->Watch(&ctx_, v1::WatchMissionRequest());
      v1::MissionStatus st;
      while (reader->Read(&st)) {
        absl::MutexLock l(&seen->mu);
        seen->latest = st;
        ++seen->statuses;
        if (st.state() == v1::MISSION_STATE_ARRIVED || st.state() == v1::MISSION_STATE_FAILED ||
            st.state() == v1::MISSION_STATE_CANCELLED) {
          seen->ended = true;
          break;
        }
      }
      const grpc::Status finished = reader->Finish();
      absl::MutexLock l(&seen->mu);
      seen->ended = true;
      seen->end = finished.ok() ? "ok" : finished.error_message();
    });
  }
  ~PilotWatch() {
    ctx_.TryCancel();
    thread_.join();
  }

 private:
  std::unique_ptr<v1::PilotService::Stub> stub_;
  grpc::ClientContext ctx_;
  std::thread thread_;
};

TEST_F(SplitDeploymentTest, DrivesAcrossTheSplitKeepsDrivingWhenCutAndCatchesUp) {
  SplitNetwork net;
  if (const std::string why = net.Create(); !why.empty()) GTEST_SKIP() << "no split network: " << why;
  // This process is on the car from here on: what it calls, the car calls. gRPC has made no
  // thread or socket yet, so all of them are made in the car's namespace.
  ASSERT_TRUE(SplitNetwork::Enter(net.car())) << "setns into " << net.car();

  Prepare(700);
  testing::ChildProcess edge(EdgeArgv(net));
  ASSERT_FALSE(edge.WaitForLine("ready:", seconds(60)).empty()) << "the edge did not come up";
  testing::ChildProcess car(CarArgv(net, 600));
  ASSERT_FALSE(car.WaitForLine("mission  ", seconds(180)).empty()) << "the mission did not start on the car";
  ConnectAsCar();
  const std::string& certs = certs_;

  Observed seen;
  PilotWatch watch(absl::StrCat(kCarAddress, ":50057"), &seen);

  const auto driving_past = [](double d) {
    return [d](const v1::MissionStatus& s) {
      return s.state() == v1::MISSION_STATE_DRIVING && s.truth_distance_m() >= d;
    };
  };

  // Bytes per tick across the link while driving: with nobody on the edge watching the car (what
  // crosses is keepalives), then with the dashboard's event stream of the car open on the edge.
  const auto bytes_per_tick = [&](double from_m, double to_m) -> double {
    if (!WaitFor(seen, driving_past(from_m), seconds(120))) return -1;
    const uint64_t b0 = net.CarLinkBytes(), t0 = seen.Latest().tick();
    if (!WaitFor(seen, driving_past(to_m), seconds(120))) return -1;
    const uint64_t b1 = net.CarLinkBytes(), t1 = seen.Latest().tick();
    return t1 > t0 ? static_cast<double>(b1 - b0) / static_cast<double>(t1 - t0) : -1;
  };
  const double idle_bytes_per_tick = bytes_per_tick(10, 30);
  ASSERT_GE(idle_bytes_per_tick, 0) << "not driving: " << seen.Latest().ShortDebugString().substr(0, 400) << " "
                                    << [&] {
                                         absl::MutexLock l(&seen.mu);
                                         return seen.end;
                                       }();
  std::atomic<bool> stop_dashboard{false};
  std::atomic<int> dashboard_events{0};
  std::thread dashboard([&] {
    if (!SplitNetwork::Enter(net.edge())) return;
    httplib::SSLClient cli(kEdgeAddress, 8080);
    cli.set_ca_cert_path((certs + "/ca.pem").c_str());
    cli.enable_server_certificate_verification(true);
    cli.set_read_timeout(5);
    (void)cli.Get(absl::StrCat("/v1/vehicles/car-1/events?access_token=", kOperatorToken), [&](const char* data, size_t n) {
      if (std::string_view(data, n).find("data:") != std::string_view::npos) ++dashboard_events;
      return !stop_dashboard.load();
    });
  });
  const auto until = Clock::now() + seconds(30);
  while (dashboard_events.load() == 0 && Clock::now() < until) std::this_thread::sleep_for(milliseconds(50));
  const double from_m = seen.Latest().truth_distance_m();
  const double watched_bytes_per_tick = bytes_per_tick(from_m, from_m + 20);
  stop_dashboard = true;
  dashboard.join();
  EXPECT_GT(dashboard_events.load(), 0) << "the edge's dashboard stream saw no status of the car";
  EXPECT_GT(watched_bytes_per_tick, idle_bytes_per_tick);

  // Per-RPC latency from the car to the edge's map service, over mutual TLS.
  auto map_rpc = v1::MapService::NewStub(rpc::MakeChannel(absl::StrCat(kEdgeAddress, ":50051")));
  std::vector<double> info_ms, search_ms;
  for (int i = 0; i < 60; ++i) {
    v1::MapInfo info;
    auto ctx = rpc::MakeClientContext(milliseconds(5000));
    auto t0 = Clock::now();
    ASSERT_TRUE(map_rpc->GetMapInfo(ctx.get(), v1::GetMapInfoRequest(), &info).ok());
    info_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    v1::SearchLandmarksRequest q;
    q.set_query("somewhere to sit");
    q.set_k(5);
    v1::SearchLandmarksResponse found;
    ctx = rpc::MakeClientContext(milliseconds(5000));
    t0 = Clock::now();
    ASSERT_TRUE(map_rpc->SearchLandmarks(ctx.get(), q, &found).ok());
    search_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  // A client without a certificate is refused by the edge.
  {
    auto plain = v1::MapService::NewStub(
        grpc::CreateChannel(absl::StrCat(kEdgeAddress, ":50051"), grpc::InsecureChannelCredentials()));
    v1::MapInfo info;
    auto ctx = rpc::MakeClientContext(milliseconds(3000));
    EXPECT_FALSE(plain->GetMapInfo(ctx.get(), v1::GetMapInfoRequest(), &info).ok());
  }

  // Cut the link mid-mission.
  ASSERT_TRUE(WaitFor(seen, driving_past(seen.Latest().truth_distance_m() + 5), seconds(120)));
  const v1::MissionStatus at_cut = seen.Latest();
  ASSERT_TRUE(net.SetCarLink(false));
  const auto cut_at = Clock::now();
  const double cut_m = at_cut.truth_distance_m();
  const uint32_t landmarks_before = at_cut.estimate().landmarks();
  ASSERT_GT(landmarks_before, 0u) << "the car's localization had no landmarks before the cut";

  // An operator on the edge adds a landmark meanwhile (REST, as the dashboard does). httplib makes
  // its socket on the calling thread: this thread moves to the edge's namespace.
  uint64_t added_revision = 0;
  std::string added_body;
  int added_status = 0;
  bool plain_http_answered = true;
  std::thread operator_desk([&] {
    if (!SplitNetwork::Enter(net.edge())) return;
    // The edge's REST API is HTTPS only: a plain HTTP request gets no answer.
    httplib::Client plain(kEdgeAddress, 8080);
    plain.set_connection_timeout(3);
    plain.set_read_timeout(3);
    plain_http_answered = static_cast<bool>(plain.Get("/v1/healthz"));
    httplib::SSLClient cli(kEdgeAddress, 8080);
    cli.set_ca_cert_path((certs + "/ca.pem").c_str());
    cli.enable_server_certificate_verification(true);
    cli.set_connection_timeout(5);
    cli.set_read_timeout(10);
    httplib::Headers headers = {{"Authorization", std::string("Bearer ") + kOperatorToken}};
    auto res = cli.Post("/v1/landmarks", headers, R"({"positionMap": {"x": 5, "y": 5}, "tag": "split test fountain"})",
                        "application/json");
    if (!res) return;
    added_status = res->status;
    added_body = res->body;
  });
  operator_desk.join();
  EXPECT_FALSE(plain_http_answered) << "the edge's REST API answered plain HTTP";
  ASSERT_EQ(added_status, 200) << added_body;
  const auto added = nlohmann::json::parse(added_body, nullptr, false);
  ASSERT_TRUE(added.is_object() && added.contains("revision")) << added_body;
  added_revision = std::stoull(added["revision"].get<std::string>());
  ASSERT_GT(added_revision, at_cut.estimate().landmark_revision());

  // The car keeps driving on its cache: 120 m more with the link down, never stopping for it.
  bool stopped_during_cut = false;
  bool landmark_during_cut = false;
  const bool drove_on = WaitFor(
      seen,
      [&](const v1::MissionStatus& s) {
        // A stop for the link (the edge's map service not answering), not one of localization's
        // own (a LOST filter relocalizing: accuracy, measured by the evaluation).
        stopped_during_cut |= (s.safe_stop() && s.reason().find("map") != std::string::npos) ||
                              s.state() == v1::MISSION_STATE_FAILED;
        landmark_during_cut |= s.estimate().landmark_revision() >= added_revision;
        // Longer than the channels' keepalive time + timeout (10 + 5 s), so the car's channels to
        // the edge find the link dead and must reconnect, not just resume a stalled connection.
        return s.truth_distance_m() >= cut_m + 120 && Clock::now() - cut_at > seconds(20);
      },
      seconds(240));
  const v1::MissionStatus at_restore = seen.Latest();
  const double cut_s = std::chrono::duration<double>(Clock::now() - cut_at).count();
  ASSERT_TRUE(drove_on) << "with the link down the car got to " << at_restore.truth_distance_m() << " m (cut at "
                        << cut_m << " m): " << at_restore.ShortDebugString().substr(0, 400);
  EXPECT_FALSE(stopped_during_cut) << "the car held a safe stop while the edge was unreachable";
  EXPECT_FALSE(landmark_during_cut) << "the landmark reached the car through a link that was down";

  // The link is back: the landmark added during the cut reaches the car's localization.
  ASSERT_TRUE(net.SetCarLink(true));
  const auto up_at = Clock::now();
  const bool caught_up = WaitFor(
      seen,
      [&](const v1::MissionStatus& s) {
        return s.estimate().landmark_revision() >= added_revision && s.estimate().landmarks() == landmarks_before + 1;
      },
      seconds(60));
  const double catch_up_s = std::chrono::duration<double>(Clock::now() - up_at).count();
  const v1::MissionStatus at_catch_up = seen.Latest();
  EXPECT_TRUE(caught_up) << "the car's localization is at revision " << at_catch_up.estimate().landmark_revision()
                         << " with " << at_catch_up.estimate().landmarks() << " landmarks; the edge added revision "
                         << added_revision << " (" << landmarks_before << " before)";

  // And the mission ends, for a reason of its own and not the split's: whether it arrives is
  // localization accuracy (the README's evaluation; ALT-Pilot does not yet hold every 600 m
  // mission on the simulator's worlds), not what this test is about.
  const std::string result = car.WaitForLine("result   ", std::chrono::minutes(5));
  ASSERT_FALSE(result.empty()) << "the car's mission did not end";
  const int car_exit = car.Wait(seconds(60));
  EXPECT_TRUE(result.find("ARRIVED") != std::string::npos ? car_exit == 0 : car_exit != 0) << result;
  EXPECT_EQ(result.find("did not answer"), std::string::npos) << result;
  std::printf("split mission: %s\n", result.c_str());

  // The car's landmark cache (for a restart without the edge) has the landmark too.
  std::ifstream cache_file(dir_ + "/work/landmarks-cache.json");
  const auto cache = nlohmann::json::parse(cache_file, nullptr, false);
  ASSERT_TRUE(cache.is_object()) << "no landmark cache on the car";
  EXPECT_GE(cache["revision"].get<uint64_t>(), added_revision);
  EXPECT_EQ(cache["landmarks"].size(), landmarks_before + 1u);

  nlohmann::json numbers = {
      {"bytes_per_tick_unwatched", idle_bytes_per_tick},
      {"bytes_per_tick_dashboard_watching", watched_bytes_per_tick},
      {"get_map_info_ms", {{"p50", Percentile(info_ms, 0.5)}, {"p90", Percentile(info_ms, 0.9)}}},
      {"search_landmarks_ms", {{"p50", Percentile(search_ms, 0.5)}, {"p90", Percentile(search_ms, 0.9)}}},
      {"cut_at_m", cut_m},
      {"driven_while_cut_m", at_restore.truth_distance_m() - cut_m},
      {"cut_wall_s", cut_s},
      {"catch_up_after_link_up_s", catch_up_s},
      {"result", result},
  };
  Report("split_deployment", "split deployment", numbers);
  edge.Kill(SIGTERM);
  EXPECT_EQ(edge.Wait(seconds(30)), 0);
}

// The same split over a link that is slow, lossy and narrow (what a car on a cellular uplink
// gets): the mission must go on without stopping for the edge, and a landmark an operator adds
// must still reach the car. What was applied and measured goes to
// tests/artifacts/split_degraded_link.json.
TEST_F(SplitDeploymentTest, OverASlowLossyLinkTheCarDrivesOnAndLandmarksStillArrive) {
  SplitNetwork net;
  if (const std::string why = net.Create(); !why.empty()) GTEST_SKIP() << "no split network: " << why;
  ASSERT_TRUE(SplitNetwork::Enter(net.car())) << "setns into " << net.car();
  Prepare(500);
  testing::ChildProcess edge(EdgeArgv(net));
  ASSERT_FALSE(edge.WaitForLine("ready:", seconds(60)).empty()) << "the edge did not come up";
  // The whole mission over the degraded link, from the car's first call to the edge.
  std::string why;
  const std::string applied = net.Degrade(150, 50, 5, 1000, &why);
  ASSERT_FALSE(applied.empty()) << why;
  testing::ChildProcess car(CarArgv(net, 350));
  ASSERT_FALSE(car.WaitForLine("mission  ", seconds(240)).empty()) << "the mission did not start on the car";
  ConnectAsCar();
  Observed seen;
  PilotWatch watch(absl::StrCat(kCarAddress, ":50057"), &seen);
  const auto driving = [](const v1::MissionStatus& s) { return s.state() == v1::MISSION_STATE_DRIVING; };
  ASSERT_TRUE(WaitFor(seen, driving, seconds(120))) << seen.Latest().ShortDebugString().substr(0, 400);

  // Per-RPC latency from the car to the edge's map service over the degraded link.
  auto map_rpc = v1::MapService::NewStub(rpc::MakeChannel(absl::StrCat(kEdgeAddress, ":50051")));
  std::vector<double> info_ms;
  int failed = 0;
  for (int i = 0; i < 30; ++i) {
    v1::MapInfo info;
    auto ctx = rpc::MakeClientContext(milliseconds(5000));
    const auto t0 = Clock::now();
    if (map_rpc->GetMapInfo(ctx.get(), v1::GetMapInfoRequest(), &info).ok()) {
      info_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    } else {
      ++failed;
    }
  }
  EXPECT_LE(failed, 3) << "of 30 GetMapInfo calls with a 5 s deadline";

  // An operator adds a landmark on the edge; the car's localization must get it over this link.
  const uint64_t added = AddLandmarkOnTheEdge(net, "degraded link fountain", &why);
  ASSERT_GT(added, 0u) << why;
  const auto added_at = Clock::now();
  bool stopped_for_link = false;
  std::string stop_reason;  // the first such stop's, to say which service and why
  const bool arrived_on_car = WaitFor(
      seen,
      [&](const v1::MissionStatus& s) {
        if (s.safe_stop() && s.reason().find("did not answer") != std::string::npos) {
          if (!stopped_for_link) stop_reason = s.reason();
          stopped_for_link = true;
        }
        return s.estimate().landmark_revision() >= added;
      },
      seconds(120));
  const double propagation_s = std::chrono::duration<double>(Clock::now() - added_at).count();
  EXPECT_TRUE(arrived_on_car) << "the landmark (revision " << added << ") did not reach the car in 120 s; it is at "
                              << seen.Latest().estimate().landmark_revision();

  const std::string result = car.WaitForLine("result   ", std::chrono::minutes(5));
  ASSERT_FALSE(result.empty()) << "the car's mission did not end";
  (void)car.Wait(seconds(60));
  {
    absl::MutexLock l(&seen.mu);
    if (seen.latest.safe_stop() && seen.latest.reason().find("did not answer") != std::string::npos) {
      if (!stopped_for_link) stop_reason = seen.latest.reason();
      stopped_for_link = true;
    }
  }
  EXPECT_FALSE(stopped_for_link) << "the car held a safe stop because a service did not answer: " << stop_reason;
  EXPECT_EQ(result.find("did not answer"), std::string::npos) << result;

  nlohmann::json numbers = {
      {"link", applied},
      {"relayed_connections", net.RelayedConnections()},
      {"get_map_info_ms", {{"p50", Percentile(info_ms, 0.5)}, {"p90", Percentile(info_ms, 0.9)}, {"failed", failed}}},
      {"landmark_propagation_s", arrived_on_car ? propagation_s : -1.0},
      {"stopped_for_link", stopped_for_link},
      {"result", result},
  };
  Report("split_degraded_link", "split deployment, degraded link", numbers);
  edge.Kill(SIGTERM);
  EXPECT_EQ(edge.Wait(seconds(30)), 0);
}

}  // namespace
}  // namespace altpilot
