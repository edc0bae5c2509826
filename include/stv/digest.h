/* digest.h: SHA-256 of a byte buffer, for the study-file digest in PNG chunks and the report. */
#ifndef STV_DIGEST_H
#define STV_DIGEST_H

#include <stddef.h>
#include <stdint.h>

#define STV_SHA256_HEX_SIZE 65 /* 64 lowercase hex digits and the NUL */

/* Incremental use: init, update any number of times, final. */
typedef struct stv_sha256_ctx {
    uint32_t h[8];         /* chaining state */
    uint64_t bytes;        /* message length so far */
    unsigned char blk[64]; /* partial block */
    size_t fill;           /* bytes in blk */
} stv_sha256_ctx;

void stv_sha256_init(stv_sha256_ctx *c);
void stv_sha256_update(stv_sha256_ctx *c, const void *data, size_t n);
void stv_sha256_final(stv_sha256_ctx *c, unsigned char out[32]);

/* One shot: the 32-byte digest, or its lowercase hex spelling in hex[65]. */
void stv_sha256(const void *data, size_t n, unsigned char out[32]);
void stv_sha256_hex(const void *data, size_t n, char hex[STV_SHA256_HEX_SIZE]);

#endif
