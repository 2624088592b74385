#include "engine/batch/paper_table2.h"

namespace evacsim::engine {

double PaperTable2Tmt(GuidanceMethod method, Messiness level) {
  // Rows: without context, with context; columns: zero, medium, high.
  constexpr double kTmt[2][3] = {{167.0, 269.2, 470.7}, {188.7, 222.7, 321.2}};
  if (method == GuidanceMethod::kHandoff) return kPaperNone;
  return kTmt[method == GuidanceMethod::kContext ? 1 : 0][int(level)];
}

}  // namespace evacsim::engine
