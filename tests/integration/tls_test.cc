// Mutual TLS between car and edge (common/rpc/tls.h) over real sockets: certificates made by
// scripts/make-test-certs.sh; a client with a certificate the CA signed gets through, a client
// without one, with one from another CA, or in plaintext is refused.
#include <cstdlib>
#include <fstream>

#include <grpcpp/create_channel.h>
#include <grpcpp/security/credentials.h>
#include <gtest/gtest.h>

#include "common/config.h"
#include "common/rpc/client.h"
#include "common/rpc/tls.h"
#include "services/map/server/map_server.h"
#include "services/map/testing/osm_fixtures.h"
#include "services/goal_gateway/server/goal_gateway_server.h"
#include "tests/integration/grpc_probe.h"
// After the headers that bring Eigen (resolv.h's `_res` macro).
#include <httplib.h>

namespace altpilot {
namespace {

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class TlsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(map::testing::TempPath("certs"));
    other_ = new std::string(map::testing::TempPath("other_certs"));
    const std::string script = std::string(ALTPILOT_SOURCE_DIR) + "/scripts/make-test-certs.sh";
    ASSERT_EQ(std::system((script + " " + *dir_ + " > /dev/null").c_str()), 0);
    ASSERT_EQ(std::system((script + " " + *other_ + " > /dev/null").c_str()), 0);
  }
  static void TearDownTestSuite() {
    (void)std::system(("rm -rf " + *dir_ + " " + *other_).c_str());
    delete dir_;
    delete other_;
  }
  void TearDown() override { rpc::SetProcessTls(nullptr); }

  // The process as node `node`, with mutual TLS on loopback too (as across the car/edge link).
  void UseTls(const std::string& node, bool plaintext_loopback = false) {
    auto c = Config::FromYaml("tls: {ca: " + *dir_ + "/ca.pem, cert: " + *dir_ + "/" + node + ".pem, key: " + *dir_ +
                              "/" + node + ".key, plaintext_loopback: " + (plaintext_loopback ? "true" : "false") + "}");
    ASSERT_TRUE(c.ok()) << c.status();
    auto tls = rpc::TlsConfigFrom(*c);
    ASSERT_TRUE(tls.ok()) << tls.status();
    ASSERT_TRUE(*tls);
    rpc::SetProcessTls(*tls);
  }
  std::unique_ptr<map::server::MapServer> StartMapService() {
    map::server::MapServerConfig mc;
    mc.server.address = "127.0.0.1:0";
    mc.server.metrics_address = "";
    mc.store_path = ":memory:";
    auto s = map::server::MapServer::Start(mc);
    EXPECT_TRUE(s.ok()) << s.status();
    return s.ok() ? std::move(*s) : nullptr;
  }
  static std::shared_ptr<grpc::Channel> SslChannel(const std::string& address, const std::string& ca,
                                                   const std::string& cert, const std::string& key) {
    grpc::SslCredentialsOptions o;
    o.pem_root_certs = Read(ca);
    if (!cert.empty()) {
      o.pem_cert_chain = Read(cert);
      o.pem_private_key = Read(key);
    }
    return grpc::CreateChannel(address, grpc::SslCredentials(o));
  }

  static std::string* dir_;
  static std::string* other_;
};

std::string* TlsTest::dir_ = nullptr;
std::string* TlsTest::other_ = nullptr;

TEST_F(TlsTest, OnlyClientsWithACertificateOfTheCaGetThrough) {
  UseTls("edge");
  auto server = StartMapService();
  ASSERT_TRUE(server);
  const std::string address = server->address();
  // The car, through the process-wide TLS (as every altpilot client).
  UseTls("car");
  EXPECT_EQ(testing::HealthCheck(rpc::MakeChannel(address), ""), 1);
  // Server-verified TLS but no client certificate; another CA's certificate; plaintext.
  EXPECT_EQ(testing::HealthCheck(SslChannel(address, *dir_ + "/ca.pem", "", ""), ""), -1);
  EXPECT_EQ(testing::HealthCheck(SslChannel(address, *dir_ + "/ca.pem", *other_ + "/car.pem", *other_ + "/car.key"), ""),
            -1);
  EXPECT_EQ(testing::HealthCheck(grpc::CreateChannel(address, grpc::InsecureChannelCredentials()), ""), -1);
  // A client that does not trust the server's CA refuses it too.
  EXPECT_EQ(testing::HealthCheck(SslChannel(address, *other_ + "/ca.pem", *dir_ + "/car.pem", *dir_ + "/car.key"), ""),
            -1);
}

TEST_F(TlsTest, LoopbackStaysPlaintextWhenConfigured) {
  UseTls("edge", /*plaintext_loopback=*/true);
  auto server = StartMapService();
  ASSERT_TRUE(server);
  EXPECT_EQ(testing::HealthCheck(grpc::CreateChannel(server->address(), grpc::InsecureChannelCredentials()), ""), 1);
  EXPECT_EQ(testing::HealthCheck(rpc::MakeChannel(server->address()), ""), 1);
  EXPECT_TRUE(rpc::IsLoopbackAddress("127.0.0.1:50051"));
  EXPECT_TRUE(rpc::IsLoopbackAddress("localhost:1"));
  EXPECT_FALSE(rpc::IsLoopbackAddress("10.200.0.1:50051"));
}

TEST_F(TlsTest, BadTlsConfigIsAClearError) {
  auto none = rpc::TlsConfigFrom(*Config::FromYaml("map: {}"));
  ASSERT_TRUE(none.ok());
  EXPECT_FALSE(*none);  // no tls: section, plaintext
  auto missing = rpc::TlsConfigFrom(*Config::FromYaml("tls: {ca: /nonexistent/ca.pem, cert: x, key: y}"));
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("/nonexistent/ca.pem"), std::string::npos);
  auto no_key = rpc::TlsConfigFrom(*Config::FromYaml("tls: {ca: " + *dir_ + "/ca.pem, cert: " + *dir_ + "/car.pem}"));
  ASSERT_FALSE(no_key.ok());
  EXPECT_NE(no_key.status().message().find("tls.key"), std::string::npos);
  const std::string not_pem = map::testing::TempPath("not.pem");
  std::ofstream(not_pem) << "hello";
  auto bad = rpc::TlsConfigFrom(*Config::FromYaml("tls: {ca: " + not_pem + ", cert: " + not_pem + ", key: " + not_pem + "}"));
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("not a PEM"), std::string::npos);
}

absl::StatusOr<std::unique_ptr<goal_gateway::server::GoalGatewayServer>> StartGateway(const std::string& cert,
                                                                                      const std::string& key) {
  goal_gateway::server::GoalGatewayServerConfig gc;
  gc.server.address = "127.0.0.1:0";
  gc.server.metrics_address = "";
  gc.rest.address = "127.0.0.1:0";
  gc.rest.tls_cert = cert;
  gc.rest.tls_key = key;
  gc.gateway.store_path = ":memory:";
  gc.gateway.map_service = "127.0.0.1:1";  // not needed for health
  return goal_gateway::server::GoalGatewayServer::Start(gc);
}

TEST_F(TlsTest, TheGatewaysRestApiSpeaksHttpsWithACertificate) {
  auto gw = StartGateway(*dir_ + "/edge.pem", *dir_ + "/edge.key");
  ASSERT_TRUE(gw.ok()) << gw.status();
  const std::string url = (*gw)->rest_url();
  ASSERT_EQ(url.rfind("https://127.0.0.1:", 0), 0u) << url;
  const int port = std::stoi(url.substr(std::string("https://127.0.0.1:").size()));
  httplib::SSLClient trusted("127.0.0.1", port);
  trusted.set_ca_cert_path((*dir_ + "/ca.pem").c_str());
  trusted.enable_server_certificate_verification(true);
  auto ok = trusted.Get("/v1/healthz");
  ASSERT_TRUE(ok) << httplib::to_string(ok.error());
  EXPECT_EQ(ok->status, 200);
  // A client that trusts another CA refuses the server; plain HTTP gets no answer.
  httplib::SSLClient other("127.0.0.1", port);
  other.set_ca_cert_path((*other_ + "/ca.pem").c_str());
  other.enable_server_certificate_verification(true);
  EXPECT_FALSE(other.Get("/v1/healthz"));
  httplib::Client plain("127.0.0.1", port);
  plain.set_read_timeout(3);
  EXPECT_FALSE(plain.Get("/v1/healthz"));
}

TEST_F(TlsTest, BadRestTlsConfigIsAClearError) {
  auto half = StartGateway(*dir_ + "/edge.pem", "");
  ASSERT_FALSE(half.ok());
  EXPECT_EQ(half.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(half.status().message().find("both cert and key"), std::string::npos) << half.status();
  auto missing = StartGateway("/nonexistent/edge.pem", *dir_ + "/edge.key");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("/nonexistent/edge.pem"), std::string::npos) << missing.status();
  const std::string not_pem = map::testing::TempPath("rest_not.pem");
  std::ofstream(not_pem) << "hello";
  auto bad = StartGateway(not_pem, not_pem);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("not a PEM"), std::string::npos) << bad.status();
}

}  // namespace
}  // namespace altpilot
