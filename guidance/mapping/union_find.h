// Disjoint sets of indices as parent links, for the connectivity the offline
// map builds (ellipse components, node selection, junction merging).
#pragma once

#include <vector>

namespace evacsim::guidance {

// The root of i's set in `parent` (parent[r] == r at a root), halving the path
// on the way so that later look-ups are short.
inline int UnionFindRoot(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

}  // namespace evacsim::guidance
