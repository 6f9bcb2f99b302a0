#include "catalogue/catalogue.hpp"

#include <vector>

#include "catalogue/groups.hpp"

namespace rotbench {

std::span<const RecordKernel> record_kernels() {
  static const std::vector<RecordKernel> all = [] {
    std::vector<RecordKernel> out;
    for (auto group :
         {catalogue::per_point_kernels, catalogue::conversion_kernels, catalogue::map_kernels,
          catalogue::interpolation_kernels, catalogue::chain_kernels, catalogue::fractal_kernels}) {
      const std::span<const RecordKernel> kernels = group();
      out.insert(out.end(), kernels.begin(), kernels.end());
    }
    return out;
  }();
  return all;
}

const RecordKernel* find_record_kernel(std::string_view name) {
  for (const RecordKernel& k : record_kernels()) {
    if (k.name == name) return &k;
  }
  return nullptr;
}

}  // namespace rotbench
