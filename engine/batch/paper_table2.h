// The paper's Table II (Sec. IV-C): mean TMT (s) on the simulated campus
// per messiness level, with and without context, over 3 runs each.
#pragma once

#include "engine/batch/paper_table1.h"
#include "engine/world/furniture_placement.h"

namespace evacsim::engine {

// kPaperNone for the hand-off method, which the table does not have.
double PaperTable2Tmt(GuidanceMethod method, Messiness level);

}  // namespace evacsim::engine
