// SPDX-License-Identifier: MIT
#include "core/balls.hpp"

namespace bpm {

namespace {
template <class T>
void apply(std::vector<T>& a, const std::vector<Index>& order) {
  std::vector<T> out(a.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = a[order[k]];
  a.swap(out);
}
}  // namespace

void Balls::permute(const std::vector<Index>& order) {
  apply(x, order), apply(v, order), apply(w, order), apply(f, order), apply(m, order);
  apply(R, order), apply(density, order), apply(mass, order), apply(inertia, order);
  apply(kn, order), apply(ks, order), apply(mu, order), apply(fixed, order), apply(groups, order);
}

}  // namespace bpm
