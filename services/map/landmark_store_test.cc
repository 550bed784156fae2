#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <thread>

#include <gtest/gtest.h>

#include "services/map/internal/pg_connection.h"
#include "services/map/landmark_store_factory.h"
#include "services/map/testing/osm_fixtures.h"
#include "services/map/testing/postgres_server.h"

namespace altpilot::map {
namespace {

Landmark Make(const std::string& tag, double lat = 48.2, double lon = 16.37) {
  Landmark lm;
  lm.tag = tag;
  lm.position = {lat, lon};
  return lm;
}

// One PostgreSQL server per test process, started on first use (SQLite-only runs never start
// one) and stopped after the last test.
class PostgresEnvironment : public ::testing::Environment {
 public:
  static absl::StatusOr<testing::PostgresServer*> Server() {
    if (!started_) {
      started_ = true;
      auto server = testing::PostgresServer::Start();
      if (server.ok()) {
        server_ = std::move(*server);
      } else {
        status_ = server.status();
      }
    }
    if (!server_) return status_;
    return server_.get();
  }
  // A new, empty database per test; its URI.
  static absl::StatusOr<std::string> NewDatabase() {
    auto server = Server();
    if (!server.ok()) return server.status();
    return (*server)->CreateDatabase("landmarks_" + std::to_string(++databases_));
  }
  void TearDown() override { server_.reset(); }

 private:
  static inline bool started_ = false;
  static inline absl::Status status_;
  static inline std::unique_ptr<testing::PostgresServer> server_;
  static inline int databases_ = 0;
};
::testing::Environment* const kPostgresEnvironment = ::testing::AddGlobalTestEnvironment(new PostgresEnvironment);

#define SKIP_WITHOUT_POSTGRES()                                                         \
  if (auto server = PostgresEnvironment::Server(); absl::IsNotFound(server.status())) { \
    GTEST_SKIP() << server.status().message();                                          \
  }

enum class Backend { kSqlite, kPostgres };

// The contract tests, run against every backend through OpenLandmarkStore.
class LandmarkStoreTest : public ::testing::TestWithParam<Backend> {
 protected:
  void SetUp() override {
    if (GetParam() == Backend::kSqlite) {
      std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
      std::replace(name.begin(), name.end(), '/', '_');
      path_ = testing::TempPath("store_" + name + ".db");
      Cleanup();
      spec_ = path_;
    } else {
      SKIP_WITHOUT_POSTGRES();
      auto uri = PostgresEnvironment::NewDatabase();
      ASSERT_TRUE(uri.ok()) << uri.status();
      spec_ = *uri;
    }
    auto s = OpenLandmarkStore(spec_);
    ASSERT_TRUE(s.ok()) << s.status();
    store_ = std::move(*s);
  }
  void TearDown() override {
    store_.reset();
    if (!path_.empty()) Cleanup();
  }
  void Cleanup() {
    for (const char* suffix : {"", "-wal", "-shm"}) std::remove((path_ + suffix).c_str());
  }
  std::string spec_;
  std::string path_;  // SQLite only
  std::unique_ptr<LandmarkStore> store_;
};

void PrintTo(Backend backend, std::ostream* os) { *os << (backend == Backend::kSqlite ? "Sqlite" : "Postgres"); }
std::string BackendName(const ::testing::TestParamInfo<Backend>& backend) {
  return ::testing::PrintToString(backend.param);
}
INSTANTIATE_TEST_SUITE_P(Backends, LandmarkStoreTest, ::testing::Values(Backend::kSqlite, Backend::kPostgres),
                         BackendName);

TEST_P(LandmarkStoreTest, CrudWithRevisions) {
  auto c = store_->Create(Make("  bench "));
  ASSERT_TRUE(c.ok()) << c.status();
  EXPECT_EQ(c->landmark.tag, "bench");
  EXPECT_EQ(c->landmark.id.rfind("lm_", 0), 0u);
  EXPECT_EQ(c->revision, 1u);
  EXPECT_GT(c->landmark.created_ms, 0);
  const std::string id = c->landmark.id;

  auto g = store_->Get(id);
  ASSERT_TRUE(g.ok());
  EXPECT_EQ(g->tag, "bench");
  Landmark up = *g;
  up.tag = "park bench";
  up.position.lat += 0.001;
  auto u = store_->Update(up);
  ASSERT_TRUE(u.ok()) << u.status();
  EXPECT_EQ(u->revision, 2u);
  EXPECT_EQ(store_->Get(id)->tag, "park bench");
  EXPECT_EQ(store_->Get(id)->created_ms, c->landmark.created_ms);

  ASSERT_TRUE(store_->Delete(id).ok());
  EXPECT_EQ(store_->Get(id).status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(store_->Delete(id).status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(store_->Update(up).status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(store_->Revision(), 3u);

  // The log is compacted: the landmark's latest change only, its deletion as a tombstone.
  auto log = store_->ChangesSince(0, 0);
  ASSERT_TRUE(log.ok());
  ASSERT_EQ(log->size(), 1u);
  EXPECT_EQ((*log)[0].kind, LandmarkChange::Kind::kDeleted);
  EXPECT_EQ((*log)[0].revision, 3u);
  EXPECT_EQ((*log)[0].landmark.tag, "park bench");
  EXPECT_EQ(store_->ChangesSince(2, 0)->size(), 1u);
  EXPECT_EQ(store_->ChangesSince(3, 0)->size(), 0u);
}

// 210,000 writes once made a log no new car could replay; compacted, catching up costs one change
// per landmark, and the store's revision still counts every write.
TEST_P(LandmarkStoreTest, TheChangeLogKeepsOneEntryPerLandmark) {
  auto a = store_->Create(Make("bench"));
  auto b = store_->Create(Make("stop sign"));
  ASSERT_TRUE(a.ok() && b.ok());
  Landmark moving = a->landmark;
  for (int i = 0; i < 300; ++i) {
    moving.position.lat += 1e-6;
    moving.tag = i % 2 ? "bench" : "park bench";
    ASSERT_TRUE(store_->Update(moving).ok()) << i;
  }
  ASSERT_TRUE(store_->Delete(b->landmark.id).ok());
  EXPECT_EQ(store_->Revision(), 303u);
  auto log = store_->ChangesSince(0, 0);
  ASSERT_TRUE(log.ok()) << log.status();
  ASSERT_EQ(log->size(), 2u);
  EXPECT_EQ((*log)[0].landmark.id, a->landmark.id);
  EXPECT_EQ((*log)[0].revision, 302u);
  EXPECT_EQ((*log)[0].landmark.tag, "bench");
  EXPECT_NEAR((*log)[0].landmark.position.lat, moving.position.lat, 1e-12);
  EXPECT_EQ((*log)[1].kind, LandmarkChange::Kind::kDeleted);
  EXPECT_EQ((*log)[1].revision, 303u);
  // A mirror that stopped at revision 150 gets the same two: replayed, it is the store.
  EXPECT_EQ(store_->ChangesSince(150, 0)->size(), 2u);
  EXPECT_EQ(store_->ChangesSince(302, 0)->size(), 1u);
  // After a reopen the revisions go on from the last write, not from the compacted log's length.
  store_.reset();
  auto reopened = OpenLandmarkStore(spec_);
  ASSERT_TRUE(reopened.ok()) << reopened.status();
  EXPECT_EQ((*reopened)->Revision(), 303u);
  auto c = (*reopened)->Create(Make("tree"));
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c->revision, 304u);
}

TEST_P(LandmarkStoreTest, TheLastChangeOfALandmarkOutlivesItsDeletion) {
  auto a = store_->Create(Make("bench"));
  ASSERT_TRUE(a.ok());
  auto last = store_->LastChange(a->landmark.id);
  ASSERT_TRUE(last.ok()) << last.status();
  ASSERT_TRUE(last->has_value());
  EXPECT_EQ((*last)->kind, LandmarkChange::Kind::kCreated);
  ASSERT_TRUE(store_->Delete(a->landmark.id).ok());
  last = store_->LastChange(a->landmark.id);
  ASSERT_TRUE(last.ok() && last->has_value());
  EXPECT_EQ((*last)->kind, LandmarkChange::Kind::kDeleted);
  EXPECT_EQ((*last)->revision, 2u);
  EXPECT_EQ((*last)->landmark.tag, "bench");
  last = store_->LastChange("lm_never");
  ASSERT_TRUE(last.ok());
  EXPECT_FALSE(last->has_value());
}

TEST_P(LandmarkStoreTest, InvalidInputIsRejectedAndChangesNothing) {
  for (const std::string& tag : std::vector<std::string>{"", "   ", "one two three four", std::string(65, 'a'), "bad\x01tag", "\xff\xfe"}) {
    auto c = store_->Create(Make(tag));
    EXPECT_EQ(c.status().code(), absl::StatusCode::kInvalidArgument) << "tag: " << tag;
  }
  EXPECT_FALSE(store_->Create(Make("bench", std::nan(""), 0)).ok());
  EXPECT_FALSE(store_->Create(Make("bench", 95, 0)).ok());
  Landmark bad_ref = Make("bench");
  bad_ref.osm_ref = "relation/x";
  EXPECT_FALSE(store_->Create(bad_ref).ok());
  EXPECT_TRUE(store_->Create(Make("café terrasse")).ok());  // UTF-8 is fine
  EXPECT_EQ(*store_->Count(), 1u);
  EXPECT_EQ(store_->Revision(), 1u);

  // A batch with one bad landmark writes nothing.
  std::vector<Landmark> batch = {Make("bench"), Make(""), Make("atm")};
  EXPECT_FALSE(store_->Upsert(batch).ok());
  EXPECT_EQ(*store_->Count(), 1u);
  EXPECT_EQ(store_->Revision(), 1u);

  Landmark dup = Make("atm");
  dup.id = store_->List(std::nullopt, 0)->front().id;
  EXPECT_EQ(store_->Create(dup).status().code(), absl::StatusCode::kAlreadyExists);
}

TEST_P(LandmarkStoreTest, UpsertByOsmRefIsIdempotent) {
  std::vector<Landmark> osm;
  for (int i = 0; i < 20; ++i) {
    Landmark lm = Make(i % 2 ? "bench" : "street lamp", 48.2 + i * 1e-4);
    lm.source = LandmarkSource::kOsm;
    lm.osm_ref = "node/" + std::to_string(1000 + i);
    osm.push_back(lm);
  }
  auto first = store_->Upsert(osm);
  ASSERT_TRUE(first.ok()) << first.status();
  EXPECT_EQ(first->size(), 20u);
  auto again = store_->Upsert(osm);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->size(), 0u);
  EXPECT_EQ(*store_->Count(), 20u);
  osm[3].tag = "bus stop";
  auto third = store_->Upsert(osm);
  ASSERT_TRUE(third.ok());
  ASSERT_EQ(third->size(), 1u);
  EXPECT_EQ((*third)[0].kind, LandmarkChange::Kind::kUpdated);
  EXPECT_EQ(*store_->Count(), 20u);
}

TEST_P(LandmarkStoreTest, BoxListing) {
  ASSERT_TRUE(store_->Create(Make("a", 48.20, 16.37)).ok());
  ASSERT_TRUE(store_->Create(Make("b", 48.21, 16.38)).ok());
  ASSERT_TRUE(store_->Create(Make("c", 48.30, 16.50)).ok());
  auto in = store_->List(LatLonBox{{48.19, 16.36}, {48.215, 16.385}}, 0);
  ASSERT_TRUE(in.ok());
  EXPECT_EQ(in->size(), 2u);
  EXPECT_EQ(store_->List(std::nullopt, 1)->size(), 1u);
  EXPECT_EQ(store_->List(LatLonBox{{49, 16}, {48, 17}}, 0).status().code(), absl::StatusCode::kInvalidArgument);
}

TEST_P(LandmarkStoreTest, DurableAcrossReopen) {
  auto c = store_->Create(Make("fountain"));
  ASSERT_TRUE(c.ok());
  ASSERT_TRUE(store_->PutFeatures("enc/3", {{c->landmark.id, {1.0f, 2.0f, 3.0f}}}).ok());
  store_.reset();
  auto reopened = OpenLandmarkStore(spec_);  // a new file handle / connection
  ASSERT_TRUE(reopened.ok()) << reopened.status();
  EXPECT_EQ((*reopened)->Get(c->landmark.id)->tag, "fountain");
  EXPECT_EQ((*reopened)->Revision(), 1u);
  auto f = (*reopened)->GetFeatures("enc/3");
  ASSERT_TRUE(f.ok());
  ASSERT_EQ(f->at(c->landmark.id).size(), 3u);
  EXPECT_FLOAT_EQ(f->at(c->landmark.id)[2], 3.0f);
  // A tag change drops the cached feature (it no longer describes the tag).
  Landmark up = c->landmark;
  up.tag = "drinking water";
  ASSERT_TRUE((*reopened)->Update(up).ok());
  EXPECT_EQ((*reopened)->GetFeatures("enc/3")->count(c->landmark.id), 0u);
  store_ = std::move(*reopened);
}

TEST_P(LandmarkStoreTest, AuditLogKeepsEachBatchOnceAndTheDecisions) {
  ASSERT_TRUE(*store_->PutEvidence("car-1/d1/1", "{\"a\":1}", 4));
  ASSERT_TRUE(*store_->PutEvidence("car-1/d1/2", "{\"a\":2}", 5));
  EXPECT_FALSE(*store_->PutEvidence("car-1/d1/1", "{\"other\":1}", 9));  // a replay changes nothing
  FindingDecision d;
  d.finding_id = "likely_missing:lm_1";
  d.status = FindingStatus::kRejected;
  d.by = "alice";
  d.time_ms = 1234;
  ASSERT_TRUE(store_->PutDecision(d).ok());
  d.status = FindingStatus::kAccepted;  // a later decision replaces it
  d.revision = 17;
  ASSERT_TRUE(store_->PutDecision(d).ok());
  store_.reset();
  auto reopened = OpenLandmarkStore(spec_);
  ASSERT_TRUE(reopened.ok()) << reopened.status();
  auto log = (*reopened)->ListEvidence();
  ASSERT_TRUE(log.ok()) << log.status();
  ASSERT_EQ(log->size(), 2u);
  EXPECT_EQ((*log)[0].first, "{\"a\":1}");
  EXPECT_EQ((*log)[0].second, 4u);
  EXPECT_EQ((*log)[1].second, 5u);
  auto decisions = (*reopened)->ListDecisions();
  ASSERT_TRUE(decisions.ok());
  ASSERT_EQ(decisions->size(), 1u);
  EXPECT_EQ((*decisions)[0].status, FindingStatus::kAccepted);
  EXPECT_EQ((*decisions)[0].by, "alice");
  EXPECT_EQ((*decisions)[0].revision, 17u);
  EXPECT_EQ((*decisions)[0].time_ms, 1234);
  store_ = std::move(*reopened);
}

TEST(LandmarkStoreOpen, UnopenablePathIsAClearError) {
  auto s = OpenLandmarkStore("/nonexistent/dir/x.db");
  EXPECT_EQ(s.status().code(), absl::StatusCode::kUnavailable);
  EXPECT_NE(s.status().message().find("/nonexistent/dir/x.db"), std::string::npos);
}

// PostgreSQL only: several clients on one database, a server crash, connection errors.
class PostgresLandmarkStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    SKIP_WITHOUT_POSTGRES();
    auto server = PostgresEnvironment::Server();
    ASSERT_TRUE(server.ok()) << server.status();
    server_ = *server;
    auto uri = PostgresEnvironment::NewDatabase();
    ASSERT_TRUE(uri.ok()) << uri.status();
    uri_ = *uri;
    db_ = uri_.substr(uri_.rfind('/') + 1);
  }
  // A new client: its own connection, as another map service would have.
  std::unique_ptr<LandmarkStore> Open() {
    auto s = OpenLandmarkStore(uri_);
    EXPECT_TRUE(s.ok()) << s.status();
    return s.ok() ? std::move(*s) : nullptr;
  }
  testing::PostgresServer* server_ = nullptr;
  std::string uri_, db_;
};

TEST_F(PostgresLandmarkStoreTest, AcknowledgedWritesSurviveAServerCrash) {
  auto store = Open();
  ASSERT_NE(store, nullptr);
  std::vector<std::string> ids;
  for (const char* tag : {"bench", "fountain", "bus stop"}) {
    auto c = store->Create(Make(tag));
    ASSERT_TRUE(c.ok()) << c.status();
    ids.push_back(c->landmark.id);
  }
  ASSERT_TRUE(store->PutFeatures("enc/2", {{ids[0], {0.5f, -1.0f}}}).ok());
  // Immediate shutdown (no checkpoint, only the WAL), then crash recovery. The store's connection
  // is dead without libpq knowing: the next write fails at BEGIN and is retried on a new one.
  ASSERT_TRUE(server_->Crash().ok());
  ASSERT_TRUE(server_->Restart().ok());
  auto next = store->Create(Make("kiosk"));
  ASSERT_TRUE(next.ok()) << next.status();
  EXPECT_EQ(next->revision, 4u);

  ASSERT_TRUE(server_->Crash().ok());  // while it is down: UNAVAILABLE naming the server
  auto down = store->Get(ids[0]);
  EXPECT_EQ(down.status().code(), absl::StatusCode::kUnavailable);
  EXPECT_NE(down.status().message().find("127.0.0.1"), std::string::npos) << down.status();
  EXPECT_EQ(store->Create(Make("atm")).status().code(), absl::StatusCode::kUnavailable);

  ASSERT_TRUE(server_->Restart().ok());
  auto back = store->Get(ids[2]);  // the same store reconnects by itself
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->tag, "bus stop");
  EXPECT_EQ(store->Revision(), 4u);
  EXPECT_EQ(*store->Count(), 4u);
  auto f = store->GetFeatures("enc/2");
  ASSERT_TRUE(f.ok()) << f.status();
  ASSERT_EQ(f->count(ids[0]), 1u);
  EXPECT_FLOAT_EQ(f->at(ids[0])[1], -1.0f);
}

TEST_F(PostgresLandmarkStoreTest, ConcurrentClientsKeepEveryAcknowledgedWrite) {
  constexpr int kClients = 4;
  constexpr int kLandmarksPerClient = 25;  // a create and an update each, plus a few shared upserts
  std::vector<std::unique_ptr<LandmarkStore>> stores;
  for (int c = 0; c < kClients; ++c) {
    stores.push_back(Open());
    ASSERT_NE(stores.back(), nullptr);
  }
  std::vector<std::vector<LandmarkChange>> acked(kClients);
  std::vector<std::vector<absl::Status>> errors(kClients);
  std::vector<std::thread> threads;
  for (int c = 0; c < kClients; ++c) {
    threads.emplace_back([&, c] {
      auto record = [&](const absl::StatusOr<LandmarkChange>& change) {
        if (change.ok()) {
          acked[c].push_back(*change);
        } else {
          errors[c].push_back(change.status());
        }
        return change.ok();
      };
      for (int n = 0; n < kLandmarksPerClient; ++n) {
        const std::string suffix = "c" + std::to_string(c) + " n" + std::to_string(n);
        auto created = stores[c]->Create(Make("lamp " + suffix, 48.2 + n * 1e-4, 16.37 + c * 1e-4));
        if (!record(created)) continue;
        Landmark lm = created->landmark;
        lm.tag = "bench " + suffix;
        record(stores[c]->Update(lm));
        if (n % 5 == 0) {  // every client also edits one shared OSM node: one create, then updates
          Landmark shared = Make("shared c" + std::to_string(c));
          shared.source = LandmarkSource::kOsm;
          shared.osm_ref = "node/77";
          auto changes = stores[c]->Upsert({shared});
          if (!changes.ok()) {
            errors[c].push_back(changes.status());
          } else {
            acked[c].insert(acked[c].end(), changes->begin(), changes->end());
          }
        }
      }
    });
  }
  for (auto& t : threads) t.join();
  for (int c = 0; c < kClients; ++c) EXPECT_TRUE(errors[c].empty()) << "client " << c << ": " << errors[c].front();

  std::map<uint64_t, LandmarkChange> by_revision;
  std::map<std::string, LandmarkChange> last_by_id;
  for (const auto& list : acked) {
    for (const auto& change : list) {
      EXPECT_TRUE(by_revision.emplace(change.revision, change).second) << "revision " << change.revision << " twice";
      auto& last = last_by_id[change.landmark.id];
      if (change.revision > last.revision) last = change;
    }
  }
  ASSERT_GE(by_revision.size(), 2u * kClients * kLandmarksPerClient + 1);
  EXPECT_EQ(by_revision.begin()->first, 1u);
  EXPECT_EQ(by_revision.rbegin()->first, by_revision.size());  // gap-free

  auto reader = Open();
  ASSERT_NE(reader, nullptr);
  EXPECT_EQ(reader->Revision(), by_revision.size());
  // The compacted log: exactly each landmark's last acknowledged change.
  auto log = reader->ChangesSince(0, 0);
  ASSERT_TRUE(log.ok()) << log.status();
  ASSERT_EQ(log->size(), last_by_id.size());
  for (const LandmarkChange& change : *log) {
    ASSERT_EQ(last_by_id.count(change.landmark.id), 1u) << change.landmark.id;
    const LandmarkChange& mine = last_by_id[change.landmark.id];
    EXPECT_EQ(change.revision, mine.revision) << change.landmark.id;
    EXPECT_EQ(change.kind, mine.kind) << change.revision;
    EXPECT_EQ(change.landmark.tag, mine.landmark.tag) << change.revision;
  }
  auto all = reader->List(std::nullopt, 0);
  ASSERT_TRUE(all.ok()) << all.status();
  EXPECT_EQ(all->size(), static_cast<size_t>(kClients * kLandmarksPerClient + 1));
  EXPECT_EQ(std::count_if(all->begin(), all->end(), [](const Landmark& l) { return l.osm_ref == "node/77"; }), 1);
  for (const Landmark& lm : *all) {  // each landmark is as its last acknowledged write left it
    ASSERT_EQ(last_by_id.count(lm.id), 1u) << lm.id;
    EXPECT_EQ(lm.tag, last_by_id[lm.id].landmark.tag);
    EXPECT_EQ(lm.revision, last_by_id[lm.id].revision);
  }
}

TEST_F(PostgresLandmarkStoreTest, ClientsShareOneSchemaAndSeeEachOthersWrites) {
  // Four services start at once on an empty database: the advisory lock lets one migrate.
  std::vector<std::unique_ptr<LandmarkStore>> stores(4);
  std::vector<std::thread> threads;
  for (auto& store : stores) threads.emplace_back([&] { store = Open(); });
  for (auto& t : threads) t.join();
  for (const auto& store : stores) ASSERT_NE(store, nullptr);
  const std::string migrations_sql = "SELECT version, applied_at FROM schema_migrations ORDER BY version";
  auto migrations = server_->Query(db_, migrations_sql);
  ASSERT_TRUE(migrations.ok()) << migrations.status();
  ASSERT_EQ(migrations->size(), 3u);
  EXPECT_EQ((*migrations)[0][0], "1");
  EXPECT_EQ((*migrations)[1][0], "2");
  EXPECT_EQ((*migrations)[2][0], "3");

  auto late = Open();  // a later start finds the schema current and migrates nothing
  ASSERT_NE(late, nullptr);
  EXPECT_EQ(*server_->Query(db_, migrations_sql), *migrations);

  auto created = stores[0]->Create(Make("bench"));
  ASSERT_TRUE(created.ok()) << created.status();
  EXPECT_EQ(late->Get(created->landmark.id)->tag, "bench");
  Landmark up = created->landmark;
  up.tag = "picnic table";
  ASSERT_TRUE(late->Update(up).ok());
  EXPECT_EQ(stores[3]->Get(up.id)->tag, "picnic table");
  EXPECT_EQ(stores[1]->Revision(), 2u);
  EXPECT_EQ(stores[2]->ChangesSince(1, 0)->size(), 1u);
}

TEST_F(PostgresLandmarkStoreTest, DeadlockedWriteIsRetried) {
  auto store = Open();
  ASSERT_NE(store, nullptr);
  auto created = store->Create(Make("bench"));
  ASSERT_TRUE(created.ok()) << created.status();
  // Another client locks the landmark's row, the store's Update takes the store lock and waits for
  // that row, then the other client asks for the store lock: a deadlock. The other session's long
  // deadlock_timeout makes the store's backend (200 ms, see PostgresServer) the one aborted (40P01).
  auto other = internal::PgConnection::Open(uri_, 5);
  ASSERT_TRUE(other.ok()) << other.status();
  PGconn* const o = (*other)->get();
  ASSERT_TRUE(internal::PgExec(o, "SET deadlock_timeout = '60s'").ok());
  ASSERT_TRUE(internal::PgExec(o, "BEGIN").ok());
  ASSERT_TRUE(internal::PgQuery(o, "SELECT 1 FROM landmarks WHERE id = $1 FOR UPDATE",
                                internal::PgParams().Text(created->landmark.id))
                  .ok());
  absl::StatusOr<LandmarkChange> updated;
  std::thread writer([&] {
    Landmark lm = created->landmark;
    lm.tag = "kiosk";
    updated = store->Update(lm);
  });
  const std::string waiting =
      "SELECT count(*) FROM pg_stat_activity WHERE datname = current_database() "
      "AND wait_event_type = 'Lock'";
  for (int i = 0; i < 500 && (*server_->Query(db_, waiting))[0][0] != "1"; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_TRUE(internal::PgQuery(o, "SELECT revision FROM store_revision FOR UPDATE").ok());
  ASSERT_TRUE(internal::PgExec(o, "COMMIT").ok());
  writer.join();
  ASSERT_TRUE(updated.ok()) << updated.status();  // retried after the deadlock, once the other committed
  EXPECT_EQ(store->Get(created->landmark.id)->tag, "kiosk");
  EXPECT_EQ(store->Revision(), 2u);
}

TEST_F(PostgresLandmarkStoreTest, NewerSchemaIsRefused) {
  ASSERT_NE(Open(), nullptr);
  ASSERT_TRUE(server_->Query(db_, "INSERT INTO schema_migrations (version) VALUES (99)").ok());
  auto s = OpenLandmarkStore(uri_);
  EXPECT_EQ(s.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_NE(s.status().message().find("schema version 99 is newer"), std::string::npos) << s.status();
}

// Needs libpq only, no server.
TEST(PostgresLandmarkStoreOpen, BadUriOrUnreachableServerIsAClearError) {
  EXPECT_EQ(OpenLandmarkStore("postgresql://127.0.0.1:notaport/landmarks").status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(OpenLandmarkStore("postgres://127.0.0.1/landmarks?no_such_option=1").status().code(),
            absl::StatusCode::kInvalidArgument);
  auto bad_escape = OpenLandmarkStore("postgresql://alice:%zz@127.0.0.1/landmarks");
  EXPECT_EQ(bad_escape.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(bad_escape.status().message().find("%zz"), std::string::npos) << bad_escape.status();

  auto port = testing::PickFreePort();  // nothing listens there
  ASSERT_TRUE(port.ok()) << port.status();
  auto down = OpenLandmarkStore("postgresql://alice:s3cret@127.0.0.1:" + std::to_string(*port) + "/landmarks");
  EXPECT_EQ(down.status().code(), absl::StatusCode::kUnavailable);
  for (const std::string& part :
       {std::string("127.0.0.1"), std::to_string(*port), std::string("landmarks"), std::string("alice")}) {
    EXPECT_NE(down.status().message().find(part), std::string::npos) << part << " in " << down.status();
  }
  EXPECT_EQ(down.status().message().find("s3cret"), std::string::npos) << down.status();
}

}  // namespace
}  // namespace altpilot::map
