/* A loader as an engine writes it against an installed morphpack: the C API alone. Decodes a
 * .mpk container (spec A.10) and compares the quantized coefficients with a reference file
 * (int32 little-endian, V*K, vertex-major: conformance/vectors/NAME.q.bin).
 *   consumer STREAM.mpk REFERENCE.q.bin   -> exit 0 and "V K F" on stdout when they agree */
#include <morphpack/morphpack.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static unsigned char* read_all(const char* path, size_t* size) {
  FILE* f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  unsigned char* data = n > 0 ? malloc((size_t)n) : NULL;
  if (data && fread(data, 1, (size_t)n, f) != (size_t)n) {
    free(data);
    data = NULL;
  }
  fclose(f);
  *size = data ? (size_t)n : 0;
  return data;
}

int main(int argc, char** argv) {
  if (argc != 3) {
    fprintf(stderr, "usage: consumer STREAM.mpk REFERENCE.q.bin\n");
    return 2;
  }
  size_t size = 0, ref_size = 0;
  unsigned char* data = read_all(argv[1], &size);
  unsigned char* ref = read_all(argv[2], &ref_size);
  if (!data || !ref) {
    fprintf(stderr, "consumer: cannot read %s\n", data ? argv[2] : argv[1]);
    return 1;
  }
  mpk_decoder* d = NULL;
  mpk_result r = mpk_decode_container(data, size, &d);
  if (r != MPK_OK) {
    fprintf(stderr, "consumer: %s: %s\n", argv[1], mpk_result_string(r));
    return 1;
  }
  mpk_info info;
  mpk_decoder_get_info(d, &info);
  size_t count = (size_t)info.vertex_count * info.basis_count;
  if (ref_size != count * 4) {
    fprintf(stderr, "consumer: %s holds %zu bytes, the stream has %zu coefficients\n", argv[2], ref_size, count);
    return 1;
  }
  int32_t* q = malloc(count * 4 + 4);
  r = mpk_decoder_get_quantized(d, q, count);
  int same = r == MPK_OK && memcmp(q, ref, count * 4) == 0; /* the test machine is little-endian */
  printf("%u %u %u\n", info.vertex_count, info.basis_count, info.frame_count);
  mpk_decoder_destroy(d);
  free(q);
  free(ref);
  free(data);
  if (!same) fprintf(stderr, "consumer: decoded coefficients differ from %s\n", argv[2]);
  return same ? 0 : 1;
}
