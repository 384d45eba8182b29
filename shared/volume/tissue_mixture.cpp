// Gaussian-mixture EM on an intensity histogram (see header).  Working on a
// histogram makes each iteration cost O(bins) instead of O(voxels).
#include "volume/tissue_mixture.h"

#include <algorithm>
#include <cmath>

namespace bf {
namespace {

constexpr int kBins = 1024;
constexpr double kPi = 3.14159265358979323846;

double logDensity(const GaussianClass& c, double x) {
  double z = (x - c.mean) / c.sigma;
  return std::log(c.weight) - std::log(c.sigma * std::sqrt(2 * kPi)) - 0.5 * z * z;
}

}  // namespace

double TissueMixture::boundary(int a, int b) const {
  const GaussianClass& ca = classes[a];
  const GaussianClass& cb = classes[b];
  double lo = ca.mean, hi = cb.mean;
  // log-ratio is positive at the darker mean and negative at the brighter one
  // for well-separated classes; bisection finds the crossing between them.
  auto f = [&](double x) { return logDensity(ca, x) - logDensity(cb, x); };
  if (f(lo) <= 0 || f(hi) >= 0) return 0.5 * (lo + hi);
  for (int it = 0; it < 100; ++it) {
    double mid = 0.5 * (lo + hi);
    (f(mid) > 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

Result<TissueMixture> fitTissueMixture(const std::vector<float>& samples, int classes, int maxIterations) {
  if (classes < 1) return Result<TissueMixture>::fail("mixture needs at least one class");
  if (samples.size() < static_cast<size_t>(classes) * 10)
    return Result<TissueMixture>::fail("too few samples for a " + std::to_string(classes) + "-class mixture");
  float lo = *std::min_element(samples.begin(), samples.end());
  float hi = *std::max_element(samples.begin(), samples.end());
  if (!(hi > lo)) return Result<TissueMixture>::fail("all intensities are equal: no tissue contrast");
  const double width = (hi - lo) / kBins;
  std::vector<double> count(kBins, 0.0), centre(kBins);
  for (int b = 0; b < kBins; ++b) centre[b] = lo + (b + 0.5) * width;
  for (float s : samples) count[std::min(kBins - 1, static_cast<int>((s - lo) / width))] += 1;
  const double total = static_cast<double>(samples.size());

  // Start from equal-mass quantile bands so the classes begin ordered.
  TissueMixture mix;
  mix.classes.resize(classes);
  {
    double acc = 0;
    int c = 0;
    std::vector<double> sum(classes, 0), sum2(classes, 0), n(classes, 0);
    for (int b = 0; b < kBins; ++b) {
      while (c < classes - 1 && acc >= total * (c + 1) / classes) ++c;
      sum[c] += count[b] * centre[b];
      sum2[c] += count[b] * centre[b] * centre[b];
      n[c] += count[b];
      acc += count[b];
    }
    for (int c2 = 0; c2 < classes; ++c2) {
      double m = n[c2] > 0 ? sum[c2] / n[c2] : lo + (c2 + 0.5) * (hi - lo) / classes;
      double var = n[c2] > 0 ? sum2[c2] / n[c2] - m * m : 0;
      mix.classes[c2] = {std::max(n[c2], 1.0) / total, m, std::sqrt(std::max(var, width * width))};
    }
  }

  std::vector<double> resp(static_cast<size_t>(kBins) * classes);
  double previous = -INFINITY;
  for (int it = 0; it < maxIterations; ++it) {
    double ll = 0;
    for (int b = 0; b < kBins; ++b) {
      if (count[b] == 0) continue;
      double mx = -INFINITY;
      for (int c = 0; c < classes; ++c) {
        resp[b * classes + c] = logDensity(mix.classes[c], centre[b]);
        mx = std::max(mx, resp[b * classes + c]);
      }
      double s = 0;
      for (int c = 0; c < classes; ++c) s += (resp[b * classes + c] = std::exp(resp[b * classes + c] - mx));
      for (int c = 0; c < classes; ++c) resp[b * classes + c] /= s;
      ll += count[b] * (mx + std::log(s));
    }
    for (int c = 0; c < classes; ++c) {
      double n = 0, m = 0, v = 0;
      for (int b = 0; b < kBins; ++b) {
        double r = count[b] * resp[b * classes + c];
        n += r;
        m += r * centre[b];
      }
      if (n <= 0) continue;
      m /= n;
      for (int b = 0; b < kBins; ++b) {
        double d = centre[b] - m;
        v += count[b] * resp[b * classes + c] * d * d;
      }
      mix.classes[c] = {n / total, m, std::sqrt(std::max(v / n, width * width))};
    }
    mix.iterations = it + 1;
    mix.logLikelihood = ll;
    if (std::fabs(ll - previous) < 1e-9 * std::fabs(ll)) break;
    previous = ll;
  }
  std::sort(mix.classes.begin(), mix.classes.end(),
            [](const GaussianClass& a, const GaussianClass& b) { return a.mean < b.mean; });
  return mix;
}

}  // namespace bf
