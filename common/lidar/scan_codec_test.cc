// The packed LiDAR scan: what it keeps, what it refuses to pack, and that hostile frames cost
// bounded memory.
#include "common/lidar/scan_codec.h"

#include <zstd.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include <gtest/gtest.h>

namespace altpilot::lidar {
namespace {

// A VLP-16-like revolution: 16 rings, 0.2° firings, ranges of a street with noise.
v1::LidarScan Revolution() {
  v1::LidarScan s;
  std::mt19937 rng(5);
  std::normal_distribution<float> noise(0, 0.02f);
  for (int a = 0; a < 1800; ++a) {
    const double az = a * 0.2 * std::numbers::pi / 180;
    for (int k = 0; k < 16; ++k) {
      const double el = (-15 + 2 * k) * std::numbers::pi / 180, r = 8 + 60 * (a % 97) / 97.0 + noise(rng);
      s.add_x(static_cast<float>(r * std::cos(el) * std::cos(az)));
      s.add_y(static_cast<float>(r * std::cos(el) * std::sin(az)));
      s.add_z(static_cast<float>(r * std::sin(el)));
      s.add_intensity(static_cast<float>((a * 7 + k) % 256) / 255.0f);
      s.add_ring(static_cast<uint32_t>(k));
      s.add_azimuth(static_cast<float>(az));
    }
  }
  s.mutable_extrinsics()->mutable_translation()->set_z(1.8);
  s.set_channels(16);
  return s;
}

TEST(ScanCodec, KeepsEveryPointWithinHalfAStep) {
  const v1::LidarScan scan = Revolution();
  v1::LidarScan packed = scan;
  ASSERT_TRUE(PackScan(kScanQuantumM, &packed));
  EXPECT_EQ(packed.x_size(), 0);
  EXPECT_EQ(packed.point_count(), static_cast<uint32_t>(scan.x_size()));
  std::printf("scan of %d points: %zu bytes as floats, %zu packed\n", scan.x_size(), scan.ByteSizeLong(),
              packed.ByteSizeLong());
  EXPECT_LT(packed.ByteSizeLong() * 2, scan.ByteSizeLong());
  v1::LidarScan back;
  ASSERT_TRUE(UnpackScan(packed, 100000, "lidar", &back).ok());
  ASSERT_EQ(back.x_size(), scan.x_size());
  EXPECT_EQ(back.channels(), 16u);
  EXPECT_DOUBLE_EQ(back.extrinsics().translation().z(), 1.8);
  for (int i = 0; i < scan.x_size(); ++i) {
    ASSERT_NEAR(back.x(i), scan.x(i), kScanQuantumM / 2 + 1e-5) << i;
    ASSERT_NEAR(back.y(i), scan.y(i), kScanQuantumM / 2 + 1e-5) << i;
    ASSERT_NEAR(back.z(i), scan.z(i), kScanQuantumM / 2 + 1e-5) << i;
    ASSERT_NEAR(back.azimuth(i), scan.azimuth(i), std::numbers::pi / 65536 + 1e-6) << i;
    ASSERT_NEAR(back.intensity(i), scan.intensity(i), 0.5 / 255 + 1e-6) << i;
    ASSERT_EQ(back.ring(i), scan.ring(i)) << i;
  }
  // The order within a ring survives: the azimuth steps are monotonic.
  for (int i = 16; i < back.azimuth_size(); ++i) ASSERT_LE(back.azimuth(i - 16), back.azimuth(i)) << i;
  // A float scan passes through as it is.
  v1::LidarScan copy;
  ASSERT_TRUE(UnpackScan(scan, 100000, "lidar", &copy).ok());
  EXPECT_EQ(copy.SerializeAsString(), scan.SerializeAsString());
}

TEST(ScanCodec, LeavesWhatDoesNotFitAsFloats) {
  const auto refused = [](auto change) {
    v1::LidarScan s = Revolution();
    change(s);
    const std::string before = s.SerializeAsString();
    const bool packed = PackScan(kScanQuantumM, &s);
    return !packed && s.SerializeAsString() == before;
  };
  EXPECT_TRUE(refused([](v1::LidarScan& s) { s.set_x(3, 200.0f); }));            // beyond ±163 m
  EXPECT_TRUE(refused([](v1::LidarScan& s) { s.set_y(3, std::nanf("")); }));
  EXPECT_TRUE(refused([](v1::LidarScan& s) { s.set_azimuth(3, -0.1f); }));       // not in [0, 2π)
  EXPECT_TRUE(refused([](v1::LidarScan& s) { s.set_intensity(3, 1.5f); }));
  EXPECT_TRUE(refused([](v1::LidarScan& s) { s.set_ring(3, 300); }));
  EXPECT_TRUE(refused([](v1::LidarScan& s) { s.mutable_ring()->RemoveLast(); }));  // ragged
  EXPECT_TRUE(refused([](v1::LidarScan& s) { s.clear_azimuth(); }));
  v1::LidarScan empty;
  EXPECT_FALSE(PackScan(kScanQuantumM, &empty));
  v1::LidarScan s = Revolution();
  EXPECT_FALSE(PackScan(0, &s));
}

TEST(ScanCodec, RefusesHostilePackedScans) {
  v1::LidarScan good = Revolution();
  ASSERT_TRUE(PackScan(kScanQuantumM, &good));
  v1::LidarScan out;
  const auto code = [&](const v1::LidarScan& s, uint64_t max_points = 100000) {
    return UnpackScan(s, max_points, "frame.lidar", &out).code();
  };
  EXPECT_EQ(code(good, 1000), absl::StatusCode::kInvalidArgument);  // more points than allowed
  v1::LidarScan both = good;
  both.add_x(1);
  EXPECT_EQ(code(both), absl::StatusCode::kInvalidArgument);
  v1::LidarScan quantum = good;
  quantum.set_quantum_m(std::nan(""));
  EXPECT_EQ(code(quantum), absl::StatusCode::kInvalidArgument);
  v1::LidarScan count = good;
  count.set_point_count(good.point_count() + 1);  // disagrees with the frame's size
  EXPECT_EQ(code(count), absl::StatusCode::kInvalidArgument);
  v1::LidarScan garbage = good;
  garbage.set_points_q_zstd("not zstd at all");
  EXPECT_EQ(code(garbage), absl::StatusCode::kInvalidArgument);
  v1::LidarScan cut = good;
  cut.mutable_points_q_zstd()->resize(cut.points_q_zstd().size() / 2);
  EXPECT_EQ(code(cut), absl::StatusCode::kInvalidArgument);
  // A frame that claims 4 billion points is refused by its stated size, before any allocation.
  v1::LidarScan bomb;
  std::string zeros(1 << 20, '\0'), packed(ZSTD_compressBound(zeros.size()), '\0');
  packed.resize(ZSTD_compress(packed.data(), packed.size(), zeros.data(), zeros.size(), 1));
  bomb.set_points_q_zstd(packed);
  bomb.set_quantum_m(0.005);
  bomb.set_point_count(0xffffffffu);
  const absl::Status s = UnpackScan(bomb, 200000, "frame.lidar", &out);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("frame.lidar"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace altpilot::lidar
