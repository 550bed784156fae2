// The quantized Grid2 form: what it keeps, what it refuses, and that hostile frames cost bounded memory.
#include "common/grid/grid_codec.h"

#include <zstd.h>

#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

namespace altpilot::grid {
namespace {

v1::Grid2 Shape(uint32_t rows, uint32_t cols) {
  v1::Grid2 g;
  g.set_rows(rows);
  g.set_cols(cols);
  g.set_resolution_m(0.2);
  return g;
}

// An ESDF-like field: signed distance to a corridor, meters.
std::vector<float> Field(uint32_t rows, uint32_t cols) {
  std::vector<float> v;
  for (uint32_t r = 0; r < rows; ++r) {
    for (uint32_t c = 0; c < cols; ++c) v.push_back(static_cast<float>(3.5 - std::abs(0.2 * r - 0.1 * rows) + 0.01 * c));
  }
  return v;
}

TEST(GridCodec, QuantizedCellsComeBackWithinHalfAQuantumAndSmallerThanFloats) {
  v1::Grid2 g = Shape(150, 300);
  const std::vector<float> cells = Field(150, 300);
  SetQuantizedCells(cells, 0.01, &g);
  EXPECT_EQ(g.data_size(), 0);
  EXPECT_LT(g.cells_q16_zstd().size(), cells.size() * sizeof(float) / 10);
  auto back = Cells(g, 1u << 24, "esdf");
  ASSERT_TRUE(back.ok()) << back.status();
  ASSERT_EQ(back->size(), cells.size());
  for (size_t i = 0; i < cells.size(); ++i) EXPECT_NEAR((*back)[i], cells[i], 0.005 + 1e-6) << i;
}

TEST(GridCodec, ExtremesSaturateAndFloatDataStillReads) {
  v1::Grid2 g = Shape(1, 5);
  SetQuantizedCells({1e9f, -1e9f, std::numeric_limits<float>::quiet_NaN(), -std::numeric_limits<float>::infinity(), -0.004f},
                    0.01, &g);
  auto back = Cells(g, 100, "esdf");
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_FLOAT_EQ((*back)[0], 327.67f);
  EXPECT_FLOAT_EQ((*back)[1], -327.67f);
  EXPECT_FLOAT_EQ((*back)[2], 0.0f);
  EXPECT_FLOAT_EQ((*back)[3], -327.67f);
  EXPECT_FLOAT_EQ((*back)[4], 0.0f);

  v1::Grid2 f = Shape(1, 2);
  f.add_data(1.5f);
  f.add_data(-2.0f);
  auto plain = Cells(f, 100, "esdf");
  ASSERT_TRUE(plain.ok());
  EXPECT_EQ(*plain, (std::vector<float>{1.5f, -2.0f}));
}

TEST(GridCodec, MalformedGridsAreRefusedWithTheField) {
  v1::Grid2 g = Shape(10, 10);
  SetQuantizedCells(Field(10, 10), 0.01, &g);
  const auto code = [](const v1::Grid2& x, uint64_t max = 1000) { return Cells(x, max, "perception.esdf").status(); };
  EXPECT_TRUE(code(g).ok());
  EXPECT_EQ(code(g, 99).code(), absl::StatusCode::kInvalidArgument);  // more cells than allowed

  v1::Grid2 both = g;
  both.add_data(1.0f);
  EXPECT_EQ(code(both).code(), absl::StatusCode::kInvalidArgument);
  v1::Grid2 quantum = g;
  quantum.set_quantum_m(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(code(quantum).code(), absl::StatusCode::kInvalidArgument);
  v1::Grid2 resized = g;
  resized.set_rows(11);  // the frame holds 10 × 10
  const absl::Status s = code(resized);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("perception.esdf"), std::string::npos) << s;
  v1::Grid2 truncated = g;
  truncated.mutable_cells_q16_zstd()->resize(truncated.cells_q16_zstd().size() / 2);
  EXPECT_EQ(code(truncated).code(), absl::StatusCode::kInvalidArgument);
  v1::Grid2 garbage = g;
  garbage.set_cells_q16_zstd(std::string(64, '\x7f'));
  EXPECT_EQ(code(garbage).code(), absl::StatusCode::kInvalidArgument);
  v1::Grid2 plain = Shape(3, 3);
  plain.add_data(1.0f);
  EXPECT_EQ(code(plain).code(), absl::StatusCode::kInvalidArgument);

  // A frame of another size (64 kB where a 10 × 10 grid holds 200 bytes) is refused undecompressed.
  std::string bomb(1 << 16, '\0');
  std::string packed(ZSTD_compressBound(bomb.size()), '\0');
  packed.resize(ZSTD_compress(packed.data(), packed.size(), bomb.data(), bomb.size(), 1));
  v1::Grid2 claims = g;
  claims.set_cells_q16_zstd(packed);
  EXPECT_EQ(code(claims).code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace altpilot::grid
