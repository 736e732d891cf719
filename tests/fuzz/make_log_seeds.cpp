// Writes the fuzzer's seed corpus: three small logs (lossless, quantized, and one with a heat variant) into DIR.
#include <string>

#include "support/synthetic_log.h"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const std::string dir = argv[1];
  tumble::test::write_synthetic_log(dir + "/lossless.h5", 6, 2, tumble::LogStorage::lossless);
  tumble::test::write_synthetic_log(dir + "/quantized.h5", 6, 2, tumble::LogStorage::quantized);
  tumble::test::write_synthetic_variant_log(dir + "/variants.h5", 6, 2, tumble::LogStorage::quantized);
  return 0;
}
