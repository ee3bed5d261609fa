// fuzz_container: mpk_decode_container (the standalone .mpk container, spec A.10) on arbitrary
// bytes (version 1 with its triangle list, version 2 with a CONNECTIVITY section instead); on
// success every query function of the C API must answer without a memory error.
#include <cstddef>
#include <cstdint>

#include "fuzz_query.h"
#include "morphpack/morphpack.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  mpk_decoder* d = nullptr;
  mpk_result r = mpk_decode_container(data, size, &d);
  (void)mpk_result_string(r);
  if (r != MPK_OK) {
    morphpack_fuzz::Check(d == nullptr);
    return 0;
  }
  morphpack_fuzz::Check(d != nullptr);
  // A decoded container has every section.
  mpk_info info{};
  mpk_decoder_get_info(d, &info);
  morphpack_fuzz::Check(mpk_decoder_sections_done(d) == 4 + info.has_connectivity + info.level_count);
  morphpack_fuzz::QueryAll(d);
  mpk_decoder_destroy(d);
  return 0;
}
