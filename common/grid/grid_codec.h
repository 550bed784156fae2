#ifndef ALTPILOT_COMMON_GRID_GRID_CODEC_H_
#define ALTPILOT_COMMON_GRID_GRID_CODEC_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "altpilot/v1/common.pb.h"

namespace altpilot::grid {

// The cells of a v1::Grid2 on the wire (common.proto): float32 `data`, or the quantized form
// `cells_q16_zstd` / `quantum_m` (int16 steps, delta along each row, one zstd frame).

// Sets `grid`'s cells to `cells` (rows · cols values in Grid2 order, rows and cols already set)
// in the quantized form at `quantum_m` (> 0): each value rounded to the nearest step, saturated
// at ±32767 steps; a non-finite value becomes the saturated step of its sign (NaN: 0). Clears
// `data`. zstd at its fastest level: a smooth ESDF compresses to a few bytes per row.
void SetQuantizedCells(const std::vector<float>& cells, double quantum_m, v1::Grid2* grid);

// `grid`'s cells in Grid2 order from either form. INVALID_ARGUMENT, naming `field`, when rows ·
// cols exceeds `max_cells` or disagrees with the values sent, both forms are present, the
// quantum is not finite and > 0, or the compressed frame is corrupt or of another size (its size
// is checked before anything is decompressed: memory stays bounded by max_cells).
absl::StatusOr<std::vector<float>> Cells(const v1::Grid2& grid, uint64_t max_cells, const std::string& field);

}  // namespace altpilot::grid

#endif  // ALTPILOT_COMMON_GRID_GRID_CODEC_H_
