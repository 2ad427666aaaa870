// libFuzzer harness: lsmap::read_dense_map (ground-truth maps) on arbitrary bytes,
// with index base 0 and 1, unbounded and bounded to 1000 target vertices.
#include <sstream>

#include "fuzz_common.h"
#include "lsmap/metrics/ground_truth.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = lsmap_fuzz::as_string(data, size);
  const std::string source = "fuzz.gt";
  for (int base : {0, 1}) {
    for (lsmap::Index target : {lsmap::Index(-1), lsmap::Index(1000)}) {
      lsmap_fuzz::expect_parse_or_input_error(source, [&] {
        std::istringstream in(text);
        lsmap::DenseMapFormat format;
        format.index_base = base;
        format.target_vertices = target;
        const std::vector<lsmap::Index> map = lsmap::read_dense_map(in, source, format);
        for (lsmap::Index v : map) {
          if (v < -1 || (target >= 0 && v >= target))
            lsmap_fuzz::violation("dense map value out of range: " + std::to_string(v));
        }
      });
    }
  }
  return 0;
}
