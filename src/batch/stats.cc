#include "batch/stats.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <queue>

namespace mbl::batch {
namespace {

double LogChoose(int n, int k) { return std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0); }

}  // namespace

double FisherExact(int a, int n1, int b, int n2) {
  if (n1 <= 0 || n2 <= 0) return 1;
  const int k = a + b, n = n1 + n2;
  const auto log_p = [&](int x) { return LogChoose(n1, x) + LogChoose(n2, k - x) - LogChoose(n, k); };
  const double observed = log_p(a);
  double p = 0;
  for (int x = std::max(0, k - n2); x <= std::min(n1, k); ++x) {
    const double lp = log_p(x);
    if (lp <= observed + 1e-7) p += std::exp(lp);  // (relative tolerance: equal tables count)
  }
  return std::min(1.0, p);
}

MannWhitney MannWhitneyU(const std::vector<double>& x, const std::vector<double>& y) {
  MannWhitney r;
  const size_t m = x.size(), n = y.size();
  if (m == 0 || n == 0) return r;
  // Ranks of the pooled sample, ties getting their mean rank.
  std::vector<std::pair<double, bool>> pooled;  // value, from x
  pooled.reserve(m + n);
  for (double v : x) pooled.emplace_back(v, true);
  for (double v : y) pooled.emplace_back(v, false);
  std::sort(pooled.begin(), pooled.end());
  const size_t total = m + n;
  double rank_sum_x = 0, tie_term = 0;
  bool ties = false;
  for (size_t i = 0; i < total;) {
    size_t j = i;
    while (j < total && pooled[j].first == pooled[i].first) ++j;
    const double t = static_cast<double>(j - i), rank = 0.5 * static_cast<double>(i + 1 + j);
    if (t > 1) ties = true, tie_term += t * t * t - t;
    for (size_t k = i; k < j; ++k)
      if (pooled[k].second) rank_sum_x += rank;
    i = j;
  }
  const double dm = static_cast<double>(m), dn = static_cast<double>(n);
  r.u = rank_sum_x - dm * (dm + 1) / 2;
  const double mean = dm * dn / 2;
  if (!ties && m <= 50 && n <= 50) {
    // count[u]: arrangements of i x's and j y's with U = u, built up over j (Mann & Whitney's recursion).
    const size_t max_u = m * n;
    std::vector<std::vector<double>> count(m + 1, std::vector<double>(max_u + 1, 0));
    for (size_t i = 0; i <= m; ++i) count[i][0] = 1;  // no y's yet
    for (size_t j = 1; j <= n; ++j) {
      std::vector<std::vector<double>> next(m + 1, std::vector<double>(max_u + 1, 0));
      next[0][0] = 1;
      for (size_t i = 1; i <= m; ++i) {
        // The largest value is an x (beating all j y's) or a y.
        for (size_t u = 0; u <= i * j; ++u) next[i][u] = (u >= j ? next[i - 1][u - j] : 0) + count[i][u];
      }
      count = std::move(next);
    }
    const std::vector<double>& c = count[m];
    const double all = std::accumulate(c.begin(), c.end(), 0.0);
    const auto u = static_cast<size_t>(std::llround(r.u));
    double low = 0, high = 0;
    for (size_t k = 0; k <= max_u; ++k) (k <= u ? low : high) += c[k];
    high += c[u];  // P(U >= u) includes u
    r.p = std::min(1.0, 2 * std::min(low, high) / all);
    r.exact = true;
    return r;
  }
  const double variance =
      dm * dn / 12 *
      ((static_cast<double>(total) + 1) - tie_term / (static_cast<double>(total) * (static_cast<double>(total) - 1)));
  if (variance <= 0) return r;  // every value the same
  const double z = std::max(0.0, std::abs(r.u - mean) - 0.5) / std::sqrt(variance);
  r.p = std::min(1.0, std::erfc(z / std::sqrt(2.0)));
  return r;
}

std::vector<double> Holm(const std::vector<double>& p) {
  std::vector<size_t> order(p.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return p[a] < p[b]; });
  std::vector<double> adjusted(p.size());
  double running = 0;
  for (size_t k = 0; k < order.size(); ++k) {
    running = std::max(running, std::min(1.0, static_cast<double>(p.size() - k) * p[order[k]]));
    adjusted[order[k]] = running;
  }
  return adjusted;
}

double ScheduleEfficiency(std::vector<double> lengths, int workers) {
  if (lengths.empty() || workers <= 0) return 1;
  std::sort(lengths.begin(), lengths.end(), std::greater<>());
  std::priority_queue<double, std::vector<double>, std::greater<>> free_at;  // when each worker is free
  for (int w = 0; w < workers; ++w) free_at.push(0);
  double makespan = 0;
  for (double l : lengths) {
    const double end = free_at.top() + l;
    free_at.pop();
    free_at.push(end);
    makespan = std::max(makespan, end);
  }
  const double sum = std::accumulate(lengths.begin(), lengths.end(), 0.0);
  return makespan > 0 ? sum / (workers * makespan) : 1;
}

}  // namespace mbl::batch
