#pragma once
// Tests for comparing two batches' results (`mbl eval compare`): Fisher's exact test on success
// counts, the Mann-Whitney U test on times, Holm's adjustment over many comparisons; and the
// efficiency a batch's job lengths allow on P workers.
#include <vector>

namespace mbl::batch {

/// Two-sided p-value of Fisher's exact test: `a` successes of `n1` against `b` of `n2` (a table
/// is as extreme when its hypergeometric probability is at most the observed one's).
double FisherExact(int a, int n1, int b, int n2);

struct MannWhitney {
  double u = 0;        ///< U of x: pairs with x > y, ties counting half
  double p = 1;        ///< two-sided
  bool exact = false;  ///< the exact distribution (no ties, both samples at most 50), else normal
};
/// The Mann-Whitney U (Wilcoxon rank-sum) test of `x` against `y`; p = 1 when either is empty.
/// The normal approximation corrects for ties and continuity.
MannWhitney MannWhitneyU(const std::vector<double>& x, const std::vector<double>& y);

/// Holm's step-down adjustment: p-values whose rejection at a level keeps the chance of any
/// false rejection among them at that level.
std::vector<double> Holm(const std::vector<double>& p);

/// The efficiency sum(lengths) / (workers x makespan) of handing jobs of these lengths out
/// longest first to `workers` (each takes the next when free): the longest job bounds it.
double ScheduleEfficiency(std::vector<double> lengths, int workers);

}  // namespace mbl::batch
