/*
 * morphpack decoder: the C API for loaders.
 *
 * Decodes the EXT_morph_pca_compression bitstream (spec/bitstream.md, Appendix A) into caller
 * memory. Safe on untrusted bytes: every entry point returns a result code and never reads
 * outside the buffers it is given; declared sizes are checked against the bytes present
 * before anything is allocated (spec A.9, resource limits).
 *
 * A stream is a sequence of sections, coarse to fine (spec A.2):
 *   HEADER, BASIS, GROUPING, COARSE, LEVEL n, LEVEL n-1, ..., LEVEL 1
 * A loader creates a decoder from the HEADER section and the full-resolution triangle list,
 * then adds the other sections in that order as they arrive. After the COARSE section, every
 * query below is valid; each LEVEL section refines the result. Vertices not yet refined take
 * their neighbourhood-average prediction from decoded neighbours.
 *
 * No function throws; no function keeps a pointer to caller memory after it returns. A decoder
 * is not thread-safe: queries on one decoder must not run concurrently (they share a cache).
 * Different decoders are independent.
 */
#ifndef MORPHPACK_H
#define MORPHPACK_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum mpk_result {
  MPK_OK = 0,
  MPK_ERROR_ARGUMENT = -1,      /* the caller's mistake: null pointer, too small a buffer */
  MPK_ERROR_TRUNCATED = -2,     /* a section ends before the data it declares */
  MPK_ERROR_MAGIC = -3,         /* not a morphpack section / container */
  MPK_ERROR_VERSION = -4,       /* a bitstream major version this decoder does not know */
  MPK_ERROR_CHECKSUM = -5,      /* a section's CRC-32 does not match its bytes */
  MPK_ERROR_CORRUPT = -6,       /* a field out of range, an impossible value */
  MPK_ERROR_TOPOLOGY = -7,      /* triangles or level grouping that no decimation produces */
  MPK_ERROR_LIMIT = -8,         /* a declared size above the decoder's limits (spec A.9) */
  MPK_ERROR_TRAILING = -9,      /* bytes left over after a section's last symbol */
  MPK_ERROR_ORDER = -10,        /* a section given out of the order of spec A.2 */
  MPK_ERROR_MEMORY = -11        /* allocation failed */
} mpk_result;

/* A static English description of a result code. */
const char* mpk_result_string(mpk_result result);
/* The enumerator's name ("MPK_ERROR_CORRUPT"), for messages and reports; "MPK_ERROR_UNKNOWN"
 * for a value that is none of them. */
const char* mpk_result_name(mpk_result result);

typedef struct mpk_info {
  uint32_t version_major;
  uint32_t version_minor;
  uint32_t vertex_count;   /* V: welded vertices the codec works on */
  uint32_t triangle_count; /* T: triangles of the full-resolution mesh */
  uint32_t frame_count;    /* F */
  uint32_t basis_count;    /* K: PCA basis vectors */
  uint32_t level_count;    /* n: decimation levels (0 = parallelogram prediction only) */
  float coefficient_step;  /* quantization step of the PCA coefficients, in position units */
  uint32_t has_connectivity; /* 1: a CONNECTIVITY section carries the triangles (A.15) */
  uint32_t has_static_tables; /* 1: BASIS, COARSE and LEVEL use static-table coding (A.16) */
} mpk_info;

/* Reads the HEADER section (spec A.3). Cheap: touches only its bytes. */
mpk_result mpk_read_header(const void* header, size_t size, mpk_info* info);

typedef struct mpk_decoder mpk_decoder;

/*
 * Creates a decoder. `triangles` holds 3 * triangle_count vertex indices (the welded
 * full-resolution connectivity, counter-clockwise as in the source); it is copied.
 * On failure *out is null and the result says why.
 */
mpk_result mpk_decoder_create(const void* header, size_t header_size, const uint32_t* triangles,
                              size_t index_count, mpk_decoder** out);
/* A HEADER with the connectivity flag (spec A.3, A.15) takes no triangles (null, 0; anything
 * else is MPK_ERROR_ARGUMENT): the next section is CONNECTIVITY, which carries them. */

/* Adds the next section in the order of spec A.2. A failed section leaves the decoder in the
 * state it had before the call; a later, correct section may still be added. */
mpk_result mpk_decoder_add_section(mpk_decoder* decoder, const void* data, size_t size);

/* The detail of the last error of this decoder ("GROUPING: level 3 removes no vertex"), or "". */
const char* mpk_decoder_last_message(const mpk_decoder* decoder);

/* The header fields of this decoder's stream. */
mpk_result mpk_decoder_get_info(const mpk_decoder* decoder, mpk_info* info);

/* How many sections have been added so far (HEADER counts as one). */
uint32_t mpk_decoder_sections_done(const mpk_decoder* decoder);

/* How many LEVEL sections have been decoded (0..level_count); only valid after COARSE. */
uint32_t mpk_decoder_levels_refined(const mpk_decoder* decoder);

/* The decoded basis: mean holds 3*F floats (x of every frame, then y, then z); basis holds
 * K*3*F floats, vector k at basis + k*3*F in the same layout. Valid after BASIS. */
mpk_result mpk_decoder_get_basis(const mpk_decoder* decoder, float* mean, float* basis);

/* Per-vertex PCA coefficients, K floats per vertex, vertex v at dst + v*stride (stride in
 * floats, >= K). Valid after COARSE. Before the last LEVEL section, the vertices of the levels
 * not yet received hold their predictions (spec A.8.5); the first coefficient, quantized or
 * position query after a section computes them (so a loader that adds every section before
 * its first query never pays for them), and can then also return MPK_ERROR_MEMORY. */
mpk_result mpk_decoder_get_coefficients(const mpk_decoder* decoder, float* dst, size_t stride);

/* The quantized integer coefficients (V*K int32, vertex-major): the values a conforming
 * decoder reproduces bit for bit (spec A.8). Valid after COARSE. */
mpk_result mpk_decoder_get_quantized(const mpk_decoder* decoder, int32_t* dst, size_t count);

/* Positions of one frame, 3 floats per vertex, vertex v at dst + v*stride (stride in floats,
 * >= 3). Valid after COARSE. */
mpk_result mpk_decoder_get_positions(const mpk_decoder* decoder, uint32_t frame, float* dst,
                                     size_t stride);

/* The triangles of the current level of detail. With dst null, *count receives the number of
 * triangles; otherwise up to capacity triangles (3 indices each) are written. */
mpk_result mpk_decoder_get_triangles(const mpk_decoder* decoder, uint32_t* dst, size_t capacity,
                                     size_t* count);

/* The full-resolution triangle list (3 indices per triangle): the one given to
 * mpk_decoder_create, or, for a stream with a CONNECTIVITY section (spec A.15), the one it
 * decoded. Valid once the triangles are known. With dst null, *count receives the number of
 * triangles; otherwise up to capacity triangles are written. */
mpk_result mpk_decoder_get_indices(const mpk_decoder* decoder, uint32_t* dst, size_t capacity,
                                   size_t* count);

void mpk_decoder_destroy(mpk_decoder* decoder);

/*
 * The standalone container (.mpk, spec A.10): the triangle list and every section in one
 * buffer. Decodes all of it; the caller destroys the decoder.
 */
mpk_result mpk_decode_container(const void* data, size_t size, mpk_decoder** out);

/*
 * As mpk_decode_container; in addition, unless message is null or message_size is 0, writes
 * why it failed, NUL-terminated and cut to message_size bytes: the section by position and
 * name, then the cause ("section 6 (LEVEL 2): residuals end early or are corrupt at vertex
 * 17"), or the container field at fault. On success the message is "".
 */
mpk_result mpk_decode_container_message(const void* data, size_t size, mpk_decoder** out, char* message,
                                        size_t message_size);

#ifdef __cplusplus
}
#endif

#endif /* MORPHPACK_H */
