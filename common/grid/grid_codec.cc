#include "common/grid/grid_codec.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "absl/strings/str_cat.h"
#include "common/codec/zstd_frame.h"

namespace altpilot::grid {

void SetQuantizedCells(const std::vector<float>& cells, double quantum_m, v1::Grid2* grid) {
  const size_t cols = grid->cols(), n = cells.size();
  std::vector<uint16_t> deltas(n);
  const double inv = 1.0 / quantum_m;
  uint16_t previous = 0;
  for (size_t i = 0; i < n; ++i) {
    if (cols > 0 && i % cols == 0) previous = 0;
    const double v = static_cast<double>(cells[i]) * inv;
    const double steps = std::isnan(v) ? 0.0 : std::clamp(std::round(v), -32767.0, 32767.0);
    const auto q = static_cast<uint16_t>(static_cast<int16_t>(steps));
    deltas[i] = static_cast<uint16_t>(q - previous);  // mod 2^16
    previous = q;
  }
  // Little-endian on the wire, whatever the host.
  std::string raw(n * 2, '\0');
  for (size_t i = 0; i < n; ++i) {
    raw[2 * i] = static_cast<char>(deltas[i] & 0xff);
    raw[2 * i + 1] = static_cast<char>(deltas[i] >> 8);
  }
  std::string packed = codec::CompressFrame(raw, 1);
  grid->clear_data();
  grid->set_cells_q16_zstd(std::move(packed));
  grid->set_quantum_m(quantum_m);
}

absl::StatusOr<std::vector<float>> Cells(const v1::Grid2& grid, uint64_t max_cells, const std::string& field) {
  const uint64_t n = static_cast<uint64_t>(grid.rows()) * grid.cols();
  if (n > max_cells) {
    return absl::InvalidArgumentError(
        absl::StrCat(field, ": ", grid.rows(), "×", grid.cols(), " cells (at most ", max_cells, ")"));
  }
  if (grid.cells_q16_zstd().empty()) {
    if (n != static_cast<uint64_t>(grid.data_size())) {
      return absl::InvalidArgumentError(absl::StrCat(field, ": ", grid.rows(), "×", grid.cols(), " cells but ",
                                                     grid.data_size(),
                                                     " values (rows·cols must equal the data size)"));
    }
    return std::vector<float>(grid.data().begin(), grid.data().end());
  }
  if (grid.data_size() > 0) {
    return absl::InvalidArgumentError(absl::StrCat(field, ": both data and cells_q16_zstd are set; send one"));
  }
  const double quantum = grid.quantum_m();
  if (!std::isfinite(quantum) || quantum <= 0) {
    return absl::InvalidArgumentError(absl::StrCat(field, ".quantum_m = ", quantum, " must be finite and > 0"));
  }
  const absl::StatusOr<std::string> raw =
      codec::DecompressFrame(grid.cells_q16_zstd(), n * 2,
                             absl::StrCat(field, ".cells_q16_zstd (", grid.rows(), "×", grid.cols(), " int16 cells)"));
  if (!raw.ok()) return raw.status();
  std::vector<float> cells(n);
  const uint64_t cols = grid.cols();
  uint16_t previous = 0;
  for (uint64_t i = 0; i < n; ++i) {
    if (i % cols == 0) previous = 0;
    const auto delta = static_cast<uint16_t>(static_cast<uint8_t>((*raw)[2 * i]) |
                                             static_cast<uint16_t>(static_cast<uint8_t>((*raw)[2 * i + 1])) << 8);
    previous = static_cast<uint16_t>(previous + delta);
    cells[i] = static_cast<float>(static_cast<int16_t>(previous) * quantum);
  }
  return cells;
}

}  // namespace altpilot::grid
