#ifndef ALTPILOT_CLIENTS_EVAL_INTERNAL_REPORT_FIGURES_H_
#define ALTPILOT_CLIENTS_EVAL_INTERNAL_REPORT_FIGURES_H_

#include <string>
#include <vector>

#include "clients/eval/eval_types.h"

// The report's figures as inline SVG, grouped under headings.
namespace altpilot::eval::internal {

struct FigureGroup {
  std::string heading;            // plain text (escaped by the page)
  std::string note;               // plain text: what the figures show, or why there are none
  std::vector<std::string> svgs;  // each one complete <svg> element
};

// Per map (sorted): trajectories, σ and error along the route of the first open-loop run at 0 %
// noise (lowest scenario, then seed, with a trace). Then APE vs map noise, Recall@K, DCLR(r) and
// the FP/FN sweeps, each only when such runs exist.
std::vector<FigureGroup> BuildFigures(const std::vector<RunRecord>& records);

// A fixed colour per method (the truth is drawn in black).
std::string MethodColor(const std::string& method);

}  // namespace altpilot::eval::internal

#endif  // ALTPILOT_CLIENTS_EVAL_INTERNAL_REPORT_FIGURES_H_
