#include "motron/metrics/best_of_n.h"

#include <algorithm>
#include <numeric>

#include "motron/error.h"

namespace motron {

std::vector<int> top_modes(const std::vector<double>& pi, int n) {
  std::vector<int> idx(pi.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) { return pi[a] > pi[b]; });
  if (n >= 0 && size_t(n) < idx.size()) idx.resize(n);
  return idx;
}

int best_candidate(const std::vector<std::vector<double>>& candidates) {
  if (candidates.empty()) throw Error("best_candidate: no candidates");
  int best = 0;
  double best_mean = 0.0;
  for (size_t c = 0; c < candidates.size(); ++c) {
    if (candidates[c].size() != candidates[0].size() || candidates[c].empty())
      throw Error("best_candidate: candidates differ in length");
    const double mean = std::accumulate(candidates[c].begin(), candidates[c].end(), 0.0) /
                        double(candidates[c].size());
    if (c == 0 || mean < best_mean) {
      best = int(c);
      best_mean = mean;
    }
  }
  return best;
}

}  // namespace motron
