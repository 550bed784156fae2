// `altpilot health` against a real `altpilot up` in its own process: services bound to 0.0.0.0
// under mutual TLS (as in a container), found through the serving file `up` writes; a service
// that does not answer; a serving file that is not one.
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "services/map/testing/osm_fixtures.h"
#include "tests/integration/child_process.h"

namespace altpilot {
namespace {

using std::chrono::milliseconds;
using testing::ChildProcess;

std::string Altpilot() { return testing::BinDir() + "/altpilot"; }

// A loopback port nothing listens on (bound, then closed).
int DeadPort() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a));
  socklen_t len = sizeof(a);
  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  close(fd);
  return ntohs(a.sin_port);
}

class HealthCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = map::testing::TempPath("health");
    ASSERT_EQ(std::system(("mkdir -p " + dir_).c_str()), 0);
    const std::string script = std::string(ALTPILOT_SOURCE_DIR) + "/scripts/make-test-certs.sh";
    ASSERT_EQ(std::system((script + " " + dir_ + "/certs > /dev/null").c_str()), 0);
  }
  void TearDown() override { (void)std::system(("rm -rf " + dir_).c_str()); }

  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = dir_ + "/" + name;
    std::ofstream(path) << text;
    return path;
  }

  std::string dir_;
};

TEST_F(HealthCommandTest, AnUpDeploymentOnAllAddressesUnderTlsIsHealthyUntilItStops) {
  const std::string certs = dir_ + "/certs";
  const std::string config = Write("edge.yaml", "services: [map, goal_gateway]\n"
                                                "tls: {ca: " + certs + "/ca.pem, cert: " + certs + "/edge.pem, key: " +
                                                    certs + "/edge.key}\n"
                                                "map:\n"
                                                "  server: {address: '0.0.0.0:0', metrics_address: ''}\n"
                                                "  landmarks: {store: " + dir_ + "/landmarks.db}\n"
                                                "  text_encoder: {kind: hashing}\n"
                                                "goal_gateway:\n"
                                                "  server: {address: '0.0.0.0:0', metrics_address: ''}\n"
                                                "  rest: {address: '127.0.0.1:0'}\n"
                                                "  goals: {store: " + dir_ + "/goals.db}\n");
  const std::string serving = dir_ + "/serving.json";
  ChildProcess up({Altpilot(), "up", "--config", config, "--serving-file", serving});
  ASSERT_FALSE(up.WaitForLine("ready:", milliseconds(60000)).empty()) << "up did not start";
  ASSERT_TRUE(std::ifstream(serving).good()) << "up wrote no serving file";

  ChildProcess health({Altpilot(), "health", "--serving-file", serving, "--json"});
  const std::string healthy = health.WaitForLine("  \"healthy\"", milliseconds(30000));
  EXPECT_EQ(health.Wait(milliseconds(30000)), 0);
  EXPECT_EQ(healthy, ": true");

  // Each check by name, in the text form.
  ChildProcess text({Altpilot(), "health", "--serving-file", serving});
  for (const char* name : {"map ", "goal_gateway ", "rest "}) {
    const std::string line = text.WaitForLine(name, milliseconds(30000));
    EXPECT_NE(line.find("SERVING"), std::string::npos) << name << line;
    EXPECT_EQ(line.find("NOT_SERVING"), std::string::npos) << name << line;
  }
  EXPECT_EQ(text.Wait(milliseconds(30000)), 0);

  // The servers on 0.0.0.0 speak TLS even on loopback: a client without the deployment's TLS
  // settings (the same addresses, no config) is refused.
  std::ifstream in(serving);
  std::string body((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = body.find("\"address\": \"0.0.0.0:");
  ASSERT_NE(at, std::string::npos) << body;
  const std::string port = body.substr(at + 20, body.find('"', at + 20) - at - 20);
  const std::string plain = Write("plain.yaml", "services: [map]\nmap: {server: {address: '127.0.0.1:" + port + "'}}\n");
  ChildProcess refused({Altpilot(), "health", "--config", plain, "--timeout", "3"});
  EXPECT_FALSE(refused.WaitForLine("map 127.0.0.1:" + port + " UNREACHABLE", milliseconds(30000)).empty());
  EXPECT_EQ(refused.Wait(milliseconds(30000)), 1);

  up.Kill(SIGTERM);
  EXPECT_EQ(up.Wait(milliseconds(10000)), 0);
  EXPECT_FALSE(std::ifstream(serving).good()) << "the serving file outlived the deployment";
  ChildProcess after({Altpilot(), "health", "--serving-file", serving});
  EXPECT_EQ(after.Wait(milliseconds(30000)), 1);
}

TEST_F(HealthCommandTest, AServiceThatDoesNotAnswerIsUnhealthy) {
  const std::string address = "127.0.0.1:" + std::to_string(DeadPort());
  const std::string config =
      Write("car.yaml", "services: [planner]\nplanner: {server: {address: '" + address + "'}}\n");
  ChildProcess health({Altpilot(), "health", "--config", config, "--timeout", "2"});
  const std::string line = health.WaitForLine("planner " + address, milliseconds(30000));
  EXPECT_NE(line.find("UNREACHABLE"), std::string::npos) << line;
  EXPECT_EQ(health.Wait(milliseconds(30000)), 1);
}

TEST_F(HealthCommandTest, ASkewedServingFileOrNoDeploymentIsAUsageError) {
  for (const std::string& text : {std::string("{\"config\": 3}"), std::string("[1, 2"), std::string("null"),
                                  std::string("{\"config\": \"\", \"set\": [], \"services\": [{\"name\": 1}]}")}) {
    const std::string path = Write("bad.json", text);
    ChildProcess health({Altpilot(), "health", "--serving-file", path});
    EXPECT_EQ(health.Wait(milliseconds(30000)), 2) << text;
  }
  ChildProcess none({"/usr/bin/env", "-u", "ALTPILOT_SERVING_FILE", Altpilot(), "health"});
  EXPECT_EQ(none.Wait(milliseconds(30000)), 2);
}

}  // namespace
}  // namespace altpilot
