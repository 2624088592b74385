// Exact Euclidean distance transform of a grid (Felzenszwalb & Huttenlocher,
// "Distance Transforms of Sampled Functions", 2012): linear in the cells.
#pragma once

#include <vector>

namespace evacsim::guidance {

// For each cell of a width x height row-major mask, the distance in cells
// from its centre to the centre of the nearest cell where `site` is true.
// Infinity where there is no site.
std::vector<double> DistanceToSites(const std::vector<bool>& site, int width, int height);

}  // namespace evacsim::guidance
